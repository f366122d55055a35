#include "mesh/seam_names.h"

namespace pattern::seam_names {

bool taken(const Garment& garment, const std::string& name, int except) {
  for (size_t s = 0; s < garment.seams.size(); ++s)
    if (static_cast<int>(s) != except && garment.seams[s].name == name) return true;
  return false;
}

std::string unused(const Garment& garment, const std::string& base, const std::string& reserved, int except) {
  const auto free = [&](const std::string& name) { return name != reserved && !taken(garment, name, except); };
  if (free(base)) return base;
  for (int k = 2;; ++k) {
    std::string name = base + "/" + std::to_string(k);
    if (free(name)) return name;
  }
}

bool named_from_pieces(const std::string& name, const std::string& base) {
  if (name == base) return true;
  return name.size() > base.size() + 1 && name.compare(0, base.size() + 1, base + "/") == 0 &&
         name.find_first_not_of("0123456789", base.size() + 1) == std::string::npos;
}

std::string base_for(const std::string& name_of_lower, const std::string& name_of_higher) {
  return name_of_lower + "+" + name_of_higher;
}

}  // namespace pattern::seam_names

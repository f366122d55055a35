#include "support/shared_meshes.h"

#include <cstdlib>

namespace pattern::testing {

std::filesystem::path shared_meshes_dir() {
  if (const char* env = std::getenv("PATTERN_SHARED_MESHES")) return env;
  return std::filesystem::path(PATTERN_SHARED_MESHES).lexically_normal();
}

std::filesystem::path shared_mesh(const std::string& relative) {
  const auto path = shared_meshes_dir() / relative;
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) ? path : std::filesystem::path();
}

}  // namespace pattern::testing

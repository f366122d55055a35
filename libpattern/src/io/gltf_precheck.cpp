#include "io/gltf_precheck.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "pattern/error.h"

namespace pattern::detail {
namespace {

std::uint32_t read_u32(std::string_view bytes, size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
  return v;
}

// The JSON of a binary glTF: version 2's first chunk, or version 1's content; nothing where the
// header does not say where it is (assimp then refuses the file itself).
std::optional<std::string_view> glb_json(std::string_view bytes) {
  if (bytes.size() < 20 || bytes.substr(0, 4) != "glTF") return std::nullopt;
  // Version 1: magic, version, length, content length, content format (0: JSON), content.
  // Version 2: magic, version, length, then chunks of length, type ("JSON" first), data.
  const bool json = read_u32(bytes, 4) == 1 ? read_u32(bytes, 16) == 0 : bytes.substr(16, 4) == "JSON";
  const std::uint64_t length = read_u32(bytes, 12);
  if (!json || length > bytes.size() - 20) return std::nullopt;
  return bytes.substr(20, length);
}

// The media type of a data URI ("image/png" of "data:image/png;base64,..."), or nothing.
std::string_view data_uri_type(std::string_view uri) {
  if (uri.substr(0, 5) != "data:") return {};
  uri.remove_prefix(5);
  return uri.substr(0, uri.find_first_of(";,"));
}

}  // namespace

void check_gltf_before_assimp(std::string_view bytes, MeshFormat format, const std::string& what) {
  if (format != MeshFormat::gltf && format != MeshFormat::glb) return;
  std::optional<std::string_view> found = format == MeshFormat::glb ? glb_json(bytes) : std::optional(bytes);
  if (!found) return;
  std::string_view text = *found;
  // A GLB's JSON chunk is padded (with spaces, by some exporters with NULs), which assimp's
  // parser stops at.
  while (!text.empty() && (text.back() == '\0' || text.back() == ' ')) text.remove_suffix(1);
  const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  // JSON that does not parse here does not parse in assimp either, which refuses the file.
  if (j.is_discarded() || !j.is_object() || !j.contains("images")) return;
  // glTF 2 lists its images; glTF 1 keys them by id, and gives a binary one's type in its
  // KHR_binary_glTF extension.
  const auto check = [&](const nlohmann::json& image, const std::string& name) {
    if (!image.is_object()) return;
    std::vector<std::string> types;
    const auto add = [&](const nlohmann::json& object, const char* key) {
      if (object.is_object() && object.contains(key) && object[key].is_string()) types.push_back(object[key].get<std::string>());
    };
    add(image, "mimeType");
    if (image.contains("extensions") && image["extensions"].is_object() && image["extensions"].contains("KHR_binary_glTF"))
      add(image["extensions"]["KHR_binary_glTF"], "mimeType");
    if (image.contains("uri") && image["uri"].is_string())
      types.emplace_back(data_uri_type(image["uri"].get<std::string>()));
    for (const std::string& type : types)
      if (!type.empty() && type.find('/') == std::string::npos)
        throw Error(ErrorCode::bad_mesh,
                    what + ": glTF image " + name + " has the MIME type \"" + type +
                        "\", which names no subtype (image/png or image/jpeg); assimp 5.2.4 crashes on it",
                    "give the image the MIME type image/png or image/jpeg, or export the file again");
  };
  const nlohmann::json& images = j["images"];
  if (images.is_array())
    for (size_t i = 0; i < images.size(); ++i) check(images[i], std::to_string(i));
  else if (images.is_object())
    for (const auto& [id, image] : images.items()) check(image, "\"" + id + "\"");
}

}  // namespace pattern::detail

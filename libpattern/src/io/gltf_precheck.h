// A check made before assimp 5.2.4 reads a glTF or GLB file. Its glTF importers take an embedded
// image's format from the part of its MIME type after '/' as strchr(type, '/') + 1, never
// testing for no '/': fuzz_import found a GLB whose "image?png" made it read address 0x1 (SEGV).
// The check parses the file's JSON (a GLB's JSON chunk, or a .gltf's whole text) and refuses
// (Error bad_mesh, naming the image) a MIME type without '/', given as "mimeType" or in a data
// URI. JSON it cannot find or parse it leaves to assimp, whose parser refuses it too (strict
// JSON, as nlohmann's), before any image is read.
#pragma once

#include <string>
#include <string_view>

#include "pattern/io/import_mesh.h"

namespace pattern::detail {

// Does nothing for formats other than glTF and GLB.
void check_gltf_before_assimp(std::string_view bytes, MeshFormat format, const std::string& what);

}  // namespace pattern::detail

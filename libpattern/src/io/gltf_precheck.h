// A check made before assimp 5.2.4 reads a glTF or GLB file. Its glTF importers take an embedded
// image's format from the part of its MIME type after '/' as strchr(type, '/') + 1, never
// testing for no '/': fuzz_import found a GLB whose "image?png" made it read address 0x1 (SEGV).
// Its data-URI parser keeps the offsets of a URI's parts in chars (negative past byte 127) and
// takes a URI starting with 0x10 as parsed already, reading offsets from it; and its JSON
// parser recurses once per nesting level.
//
// The check reads the file's JSON (a GLB's JSON chunk, or a .gltf's whole text) as assimp's
// parser does, up to the first NUL and with escapes decoded, and refuses (Error bad_mesh, naming
// the key, its byte offset and its value): a "mimeType" whose value, as a C string, has no '/';
// a "uri" starting with 0x10, or a data URI whose data starts past byte 127 or whose media type
// has no '/'; and nesting over 1000 deep. It looks at every such key, wherever it is and
// however often. JSON it cannot read (a string that does not end, a bad escape) it leaves to
// assimp, whose parser refuses it too, before any image or URI is read.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace pattern::detail {

// A .gltf file's text.
void check_gltf_before_assimp(std::string_view text, const std::string& what);
// A GLB file's bytes: its JSON chunk.
void check_glb_before_assimp(std::string_view bytes, const std::string& what);
// A GLB file, from its header and JSON chunk only (its binary chunk may be most of the file).
void check_glb_file_before_assimp(const std::filesystem::path& file, const std::string& what);

}  // namespace pattern::detail

// Cheap checks made before assimp 5.2.4 reads a COLLADA or 3DS file. assimp trusts the sizes such
// files declare and reserves memory for them before reading a value: fuzz_import found a 3DS
// keyframe track declaring 3e9 keys (a 73 GB reserve) and COLLADA files that made it ask for
// 26 GB (docs/robustness.md). In Release that ends in std::bad_alloc; under ASan, or on a machine
// that overcommits, it aborts or swaps. A declared size can never need more values than the file
// has bytes, so each check compares the sizes with the bytes there are, and refuses the file
// (Error bad_mesh naming the element, its byte offset and the size) before assimp sees it.
#pragma once

#include <string>
#include <string_view>

#include "pattern/io/import_mesh.h"

namespace pattern::detail {

// COLLADA: every <..._array count>, every primitive element's count times its points per
// primitive times its index stride (<input offset> + 1), every <vcount> sum and <vertex_weights
// count> against the file's size; and the text of every <p> must be indices only (assimp 5.2.4
// loops forever, growing a vector, on any other character there).
void check_collada_sizes(std::string_view bytes, const std::string& what);

// 3DS: every chunk's length against its parent's remaining bytes, and the counts of vertex,
// face, texture-coordinate and keyframe-track chunks against their chunk's length.
void check_3ds_sizes(std::string_view bytes, const std::string& what);

// Runs the check of `format` (none for the other formats).
void check_sizes_before_assimp(std::string_view bytes, MeshFormat format, const std::string& what);

}  // namespace pattern::detail

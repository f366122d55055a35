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

namespace pattern::detail {

// The checks (sizes against the bytes the file has, indices against their arrays):
// - COLLADA: every <..._array count>; every primitive element's count times its points per
//   primitive times its index stride (<input offset> + 1); every <vcount> sum and
//   <vertex_weights count>; every <accessor> inside the array it reads; skin joint and weight
//   indices inside their arrays and a <vertex_weights> entry for every vertex; and the text of
//   every <p> must be indices only (assimp 5.2.4 loops forever, growing a vector, on any other
//   character there).
// - 3DS: the length of every chunk inside a chunk assimp descends into, against its parent's
//   remaining bytes; and the counts of vertex, face, face-material, texture-coordinate and
//   keyframe-track chunks against their chunk's length.
void check_collada_before_assimp(std::string_view bytes, const std::string& what);
void check_3ds_before_assimp(std::string_view bytes, const std::string& what);

}  // namespace pattern::detail

// Wavefront OBJ text of a triangle mesh, every coordinate with 17 significant digits so that
// it reads back bit for bit.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

// `comment` goes on a first line after '# '. `uv`, when given (#V), adds vt lines and f v/vt.
std::string obj_text(const TriangleMesh& mesh, std::string_view comment, const std::vector<Vec2>* uv = nullptr);

// The pattern: the same vertices in the same order and the same faces, at (x, y, 0).
std::string flat_obj_text(const std::vector<Vec2>& flat, const std::vector<std::array<int, 3>>& triangles,
                          std::string_view comment);

}  // namespace pattern

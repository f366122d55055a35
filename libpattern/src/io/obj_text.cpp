#include "pattern/io/obj_text.h"

#include "pattern/io/output_dir.h"

namespace pattern {
namespace {

void append_faces(std::string& out, const std::vector<std::array<int, 3>>& triangles, bool with_uv) {
  for (const auto& t : triangles) {
    out += 'f';
    for (int v : t) {
      const std::string index = std::to_string(v + 1);
      out += ' ' + index;
      if (with_uv) out += '/' + index;
    }
    out += '\n';
  }
}

}  // namespace

std::string obj_text(const TriangleMesh& mesh, std::string_view comment, const std::vector<Vec2>* uv) {
  std::string out = "# " + std::string(comment) + "\n";
  out.reserve(out.size() + 80 * mesh.positions.size() + 24 * mesh.triangles.size());
  for (const auto& p : mesh.positions)
    out += "v " + full_precision(p.x()) + ' ' + full_precision(p.y()) + ' ' + full_precision(p.z()) + '\n';
  if (uv)
    for (const auto& q : *uv) out += "vt " + full_precision(q.x()) + ' ' + full_precision(q.y()) + '\n';
  append_faces(out, mesh.triangles, uv != nullptr);
  return out;
}

std::string flat_obj_text(const std::vector<Vec2>& flat, const std::vector<std::array<int, 3>>& triangles,
                          std::string_view comment) {
  std::string out = "# " + std::string(comment) + "\n";
  for (const auto& q : flat) out += "v " + full_precision(q.x()) + ' ' + full_precision(q.y()) + " 0\n";
  append_faces(out, triangles, false);
  return out;
}

}  // namespace pattern

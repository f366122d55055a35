// CGAL's orient_polygon_soup (Gueziec et al., "Cutting and stitching") behind a CGAL-free
// function. It needs no kernel: the points are only copied when a vertex is duplicated.
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>

#include <array>
#include <cstddef>
#include <vector>

#include "pattern/mesh/validate.h"

namespace pattern {
namespace {

// CGAL copies the visitor, so it holds pointers to our records.
struct Recorder : CGAL::Polygon_mesh_processing::Default_orientation_visitor {
  std::vector<std::uint8_t>* reversed = nullptr;
  std::vector<int>* origin = nullptr;
  void polygon_orientation_reversed(std::size_t f) { (*reversed)[f] ^= 1; }
  void duplicated_vertex(std::size_t old_id, std::size_t new_id) {
    if (origin->size() <= new_id) origin->resize(new_id + 1, -1);
    (*origin)[new_id] = (*origin)[old_id];
  }
};

}  // namespace

int orient_and_split_with_cgal(TriangleMesh& mesh, std::vector<std::uint8_t>& reversed, std::vector<int>& origin) {
  std::vector<Vec3> points = mesh.positions;
  std::vector<std::array<std::size_t, 3>> polygons(mesh.triangles.size());
  for (size_t f = 0; f < polygons.size(); ++f)
    for (int k = 0; k < 3; ++k) polygons[f][k] = static_cast<std::size_t>(mesh.triangles[f][k]);
  reversed.assign(polygons.size(), 0);
  origin.resize(points.size());
  for (size_t v = 0; v < points.size(); ++v) origin[v] = static_cast<int>(v);
  Recorder recorder;
  recorder.reversed = &reversed;
  recorder.origin = &origin;
  CGAL::Polygon_mesh_processing::orient_polygon_soup(points, polygons,
                                                     CGAL::parameters::visitor(recorder));
  const int added = static_cast<int>(points.size() - mesh.positions.size());
  origin.resize(points.size(), -1);
  mesh.positions = std::move(points);
  for (size_t f = 0; f < polygons.size(); ++f)
    for (int k = 0; k < 3; ++k) mesh.triangles[f][k] = static_cast<int>(polygons[f][k]);
  return added;
}

}  // namespace pattern

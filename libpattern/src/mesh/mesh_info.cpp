#include "pattern/mesh/mesh_info.h"

#include <algorithm>
#include <cmath>

#include "pattern/error.h"

namespace pattern {

MeshInfo mesh_info(const TriangleMesh& mesh) {
  MeshInfo info;
  info.vertices = mesh.vertex_count();
  info.faces = mesh.face_count();
  const MeshInspection inspection = inspect_mesh(mesh, false);
  info.problems = inspection.findings;
  info.components = inspection.component_count;
  info.coincident_vertices = inspection.coincident_vertices;
  if (inspection.has(MeshProblem::empty) || inspection.has(MeshProblem::bad_index)) return info;
  std::vector<std::uint8_t> referenced(mesh.vertex_count(), 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) referenced[v] = 1;
  info.referenced_vertices = static_cast<int>(std::count(referenced.begin(), referenced.end(), 1));
  const bool finite = !inspection.has(MeshProblem::non_finite);
  if (finite) info.box = bounding_box(mesh);

  // Distinct undirected edges of non-degenerate faces, with their face counts.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (int f = 0; f < mesh.face_count(); ++f) {
    const auto& t = mesh.triangles[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    if (finite) {
      const Vec3& a = mesh.positions[t[0]];
      info.area += 0.5 * (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm();
    }
    for (int k = 0; k < 3; ++k) edges.push_back(std::minmax(t[k], t[(k + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  std::vector<double> lengths;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    ++info.edges;
    info.boundary_edges += j - i == 1;
    if (finite) lengths.push_back((mesh.positions[edges[i].first] - mesh.positions[edges[i].second]).norm());
    i = j;
  }
  if (!lengths.empty()) {
    LengthStats& s = info.edge_lengths;
    s.count = static_cast<int>(lengths.size());
    s.min = *std::min_element(lengths.begin(), lengths.end());
    s.max = *std::max_element(lengths.begin(), lengths.end());
    double sum = 0.0;
    for (double l : lengths) sum += l;
    s.mean = sum / s.count;
    double sq = 0.0;
    for (double l : lengths) sq += (l - s.mean) * (l - s.mean);
    s.stddev = std::sqrt(sq / s.count);
  }

  if (inspection.has(MeshProblem::degenerate_face)) {
    info.not_manifold_because = "it has degenerate faces";
    return info;
  }
  try {
    const Topology topo = build_topology(mesh, "mesh");
    info.manifold = true;
    info.boundary_loops = static_cast<int>(topo.boundary_loops.size());
    info.component_info.resize(topo.component_count);
    std::vector<int> vertex_component(mesh.vertex_count(), -1);
    for (int f = 0; f < mesh.face_count(); ++f) {
      const int c = topo.face_component[f];
      ++info.component_info[c].faces;
      for (int v : mesh.triangles[f]) vertex_component[v] = c;
    }
    for (int v = 0; v < mesh.vertex_count(); ++v)
      if (vertex_component[v] >= 0) ++info.component_info[vertex_component[v]].vertices;
    for (int e = 0; e < topo.edge_count(); ++e) ++info.component_info[vertex_component[topo.edges[e][0]]].edges;
    for (const auto& loop : topo.boundary_loops) ++info.component_info[vertex_component[loop[0]]].boundary_loops;
    for (ComponentInfo& c : info.component_info) {
      c.euler_characteristic = c.vertices - c.edges + c.faces;
      c.genus = (2 - c.euler_characteristic - c.boundary_loops) / 2;
    }
    if (topo.component_count == 1) info.genus = info.component_info[0].genus;
  } catch (const Error& e) {
    info.not_manifold_because = e.message();
    const std::string prefix = "mesh: ";
    if (info.not_manifold_because.rfind(prefix, 0) == 0) info.not_manifold_because.erase(0, prefix.size());
  }
  return info;
}

nlohmann::json to_json(const MeshInfo& info) {
  nlohmann::json j;
  j["vertices"] = info.vertices;
  j["referenced_vertices"] = info.referenced_vertices;
  j["faces"] = info.faces;
  j["edges"] = info.edges;
  j["boundary_edges"] = info.boundary_edges;
  j["components"] = info.components;
  j["coincident_vertices"] = info.coincident_vertices;
  j["manifold"] = info.manifold;
  if (!info.manifold) j["not_manifold_because"] = info.not_manifold_because;
  if (info.boundary_loops) j["boundary_loops"] = *info.boundary_loops;
  if (info.genus) j["genus"] = *info.genus;
  if (!info.component_info.empty()) {
    nlohmann::json comps = nlohmann::json::array();
    for (const ComponentInfo& c : info.component_info)
      comps.push_back({{"vertices", c.vertices},
                       {"faces", c.faces},
                       {"edges", c.edges},
                       {"boundary_loops", c.boundary_loops},
                       {"euler_characteristic", c.euler_characteristic},
                       {"genus", c.genus}});
    j["component_info"] = comps;
  }
  if (info.box) {
    j["bounding_box"] = {{"min", {info.box->min.x(), info.box->min.y(), info.box->min.z()}},
                         {"max", {info.box->max.x(), info.box->max.y(), info.box->max.z()}},
                         {"size", {info.box->max.x() - info.box->min.x(), info.box->max.y() - info.box->min.y(),
                                   info.box->max.z() - info.box->min.z()}}};
    j["area"] = info.area;
  }
  if (info.edge_lengths.count > 0)
    j["edge_length"] = {{"min", info.edge_lengths.min},
                        {"mean", info.edge_lengths.mean},
                        {"max", info.edge_lengths.max},
                        {"stddev", info.edge_lengths.stddev}};
  nlohmann::json problems = nlohmann::json::array();
  for (const MeshFinding& f : info.problems) {
    nlohmann::json p = {{"problem", std::string(to_string(f.problem))}, {"count", f.count}, {"message", f.message}};
    if (f.element >= 0) p["element"] = f.element;
    if (f.problem != MeshProblem::non_finite) p["position"] = {f.position.x(), f.position.y(), f.position.z()};
    problems.push_back(p);
  }
  j["problems"] = problems;
  return j;
}

}  // namespace pattern

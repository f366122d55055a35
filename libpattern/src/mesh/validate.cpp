#include "pattern/mesh/validate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mesh/disjoint_sets.h"
#include "pattern/error.h"
#include "pattern/format.h"

namespace pattern {

std::string_view to_string(MeshProblem problem) {
  switch (problem) {
    case MeshProblem::empty: return "empty";
    case MeshProblem::non_finite: return "non_finite";
    case MeshProblem::bad_index: return "bad_index";
    case MeshProblem::degenerate_face: return "degenerate_face";
    case MeshProblem::zero_area_face: return "zero_area_face";
    case MeshProblem::unreferenced_vertex: return "unreferenced_vertex";
    case MeshProblem::non_manifold_edge: return "non_manifold_edge";
    case MeshProblem::inconsistent_orientation: return "inconsistent_orientation";
    case MeshProblem::non_manifold_vertex: return "non_manifold_vertex";
    case MeshProblem::several_components: return "several_components";
  }
  return "?";
}

std::string_view to_string(MeshRepair repair) {
  switch (repair) {
    case MeshRepair::drop_degenerate: return "drop_degenerate";
    case MeshRepair::drop_unreferenced: return "drop_unreferenced";
    case MeshRepair::split_nonmanifold: return "split_nonmanifold";
    case MeshRepair::orient: return "orient";
    case MeshRepair::largest_component: return "largest_component";
  }
  return "?";
}

namespace {
constexpr MeshRepair all_repairs[] = {MeshRepair::drop_degenerate, MeshRepair::drop_unreferenced,
                                      MeshRepair::split_nonmanifold, MeshRepair::orient,
                                      MeshRepair::largest_component};
}

std::optional<MeshRepair> parse_mesh_repair(std::string_view name) {
  for (MeshRepair r : all_repairs)
    if (name == to_string(r)) return r;
  return std::nullopt;
}

std::string mesh_repair_names() {
  std::string text;
  for (MeshRepair r : all_repairs) text += (text.empty() ? "" : ", ") + std::string(to_string(r));
  return text;
}

bool MeshInspection::has(MeshProblem problem) const { return find(problem) != nullptr; }

const MeshFinding* MeshInspection::find(MeshProblem problem) const {
  for (const MeshFinding& f : findings)
    if (f.problem == problem) return &f;
  return nullptr;
}

bool is_zero_area(const TriangleMesh& mesh, int face, double ratio) {
  const auto& t = mesh.triangles[face];
  const Vec3& a = mesh.positions[t[0]];
  const Vec3& b = mesh.positions[t[1]];
  const Vec3& c = mesh.positions[t[2]];
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return (b - a).cross(c - a).norm() <= ratio * longest;
}

namespace {

std::string face_text(const TriangleMesh& mesh, int f) {
  const auto& t = mesh.triangles[f];
  return "face " + std::to_string(f) + " (" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
         std::to_string(t[2]) + ")";
}

Vec3 centroid(const TriangleMesh& mesh, int f) {
  const auto& t = mesh.triangles[f];
  return (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
}

struct Half {
  int lo, hi, face;
  bool forward;
};

// Halfedges of the faces that do not repeat a vertex, sorted by undirected edge then face.
std::vector<Half> sorted_halfedges(const TriangleMesh& mesh) {
  std::vector<Half> halves;
  halves.reserve(3 * mesh.triangles.size());
  for (int f = 0; f < mesh.face_count(); ++f) {
    const auto& t = mesh.triangles[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      halves.push_back({std::min(a, b), std::max(a, b), f, a < b});
    }
  }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.face < y.face;
  });
  return halves;
}

// Components: faces joined through shared edges. Labels by smallest face id.
std::vector<int> face_components(const TriangleMesh& mesh, const std::vector<Half>& halves, int& count) {
  DisjointSets sets(mesh.face_count());
  for (size_t i = 0; i + 1 < halves.size(); ++i)
    if (halves[i].lo == halves[i + 1].lo && halves[i].hi == halves[i + 1].hi) sets.unite(halves[i].face, halves[i + 1].face);
  std::vector<int> label(mesh.face_count(), -1), component(mesh.face_count());
  count = 0;
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int r = sets.find(f);
    if (label[r] < 0) label[r] = count++;
    component[f] = label[r];
  }
  return component;
}

}  // namespace

MeshInspection inspect_mesh(const TriangleMesh& mesh, bool expect_single_component, double zero_area_ratio) {
  MeshInspection out;
  const int nv = mesh.vertex_count(), nf = mesh.face_count();
  auto add = [&](MeshProblem p, int count, int element, const Vec3& where, std::string message) {
    out.findings.push_back({p, count, element, where, std::move(message)});
  };
  if (nv == 0 || nf == 0) {
    add(MeshProblem::empty, 1, -1, Vec3::Zero(),
        "the mesh is empty (" + std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces)");
    return out;
  }
  {
    int count = 0, first = -1;
    for (int v = 0; v < nv; ++v)
      if (!mesh.positions[v].allFinite()) {
        if (first < 0) first = v;
        ++count;
      }
    if (count) {
      const Vec3& p = mesh.positions[first];
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "(%g, %g, %g)", p.x(), p.y(), p.z());
      add(MeshProblem::non_finite, count, first, Vec3::Zero(),
          "vertex " + std::to_string(first) + " has a NaN or infinite coordinate " + buffer);
    }
  }
  {
    int count = 0, first = -1;
    for (int f = 0; f < nf; ++f)
      for (int v : mesh.triangles[f])
        if (v < 0 || v >= nv) {
          if (first < 0) first = f;
          ++count;
          break;
        }
    if (count)
      add(MeshProblem::bad_index, count, first, Vec3::Zero(),
          face_text(mesh, first) + " refers to a vertex outside 0.." + std::to_string(nv - 1));
  }
  if (!out.findings.empty()) return out;  // the geometric checks below need valid data

  {
    int degenerate = 0, first_degenerate = -1, zero = 0, first_zero = -1;
    for (int f = 0; f < nf; ++f) {
      const auto& t = mesh.triangles[f];
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        if (first_degenerate < 0) first_degenerate = f;
        ++degenerate;
      } else if (is_zero_area(mesh, f, zero_area_ratio)) {
        if (first_zero < 0) first_zero = f;
        ++zero;
      }
    }
    if (degenerate)
      add(MeshProblem::degenerate_face, degenerate, first_degenerate, centroid(mesh, first_degenerate),
          face_text(mesh, first_degenerate) + " at " + format_point(centroid(mesh, first_degenerate)) +
              " repeats a vertex (degenerate face)");
    if (zero)
      add(MeshProblem::zero_area_face, zero, first_zero, centroid(mesh, first_zero),
          face_text(mesh, first_zero) + " at " + format_point(centroid(mesh, first_zero)) +
              " has zero area (its corners are on one line)");
  }
  std::vector<std::uint8_t> referenced(nv, 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) referenced[v] = 1;
  {
    int count = 0, first = -1;
    for (int v = 0; v < nv; ++v)
      if (!referenced[v]) {
        if (first < 0) first = v;
        ++count;
      }
    if (count)
      add(MeshProblem::unreferenced_vertex, count, first, mesh.positions[first],
          "vertex " + std::to_string(first) + " at " + format_point(mesh.positions[first]) + " belongs to no face");
  }

  const std::vector<Half> halves = sorted_halfedges(mesh);
  std::vector<std::uint8_t> on_bad_edge(nv, 0);
  std::vector<std::pair<int, int>> links;  // face pairs across two-face edges, with their edge
  std::vector<std::array<int, 2>> link_edges;
  {
    int nm = 0, nm_first = -1, bad_orient = 0, orient_first = -1;
    std::string nm_text, orient_text;
    Vec3 nm_where = Vec3::Zero(), orient_where = Vec3::Zero();
    for (size_t i = 0; i < halves.size();) {
      size_t j = i;
      while (j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi) ++j;
      const Half& h = halves[i];
      auto edge = [&] {
        return "edge (" + std::to_string(h.lo) + ", " + std::to_string(h.hi) + ") at " +
               format_point((mesh.positions[h.lo] + mesh.positions[h.hi]) / 2.0);
      };
      if (j - i > 2) {
        if (nm_first < 0) {
          nm_first = h.face;
          nm_where = (mesh.positions[h.lo] + mesh.positions[h.hi]) / 2.0;
          nm_text = edge() + " is shared by " + std::to_string(j - i) + " faces, among them " + face_text(mesh, halves[i].face) +
                    " and " + face_text(mesh, halves[i + 2].face) + " (non-manifold edge)";
        }
        ++nm;
        on_bad_edge[h.lo] = on_bad_edge[h.hi] = 1;
      } else if (j - i == 2) {
        if (halves[i].forward == halves[i + 1].forward) {
          if (orient_first < 0) {
            orient_first = halves[i + 1].face;
            orient_where = (mesh.positions[h.lo] + mesh.positions[h.hi]) / 2.0;
            orient_text = face_text(mesh, halves[i].face) + " and " + face_text(mesh, halves[i + 1].face) + " traverse " +
                          edge() + " in the same direction (inconsistent orientation)";
          }
          ++bad_orient;
        }
        links.push_back({halves[i].face, halves[i + 1].face});
        link_edges.push_back({h.lo, h.hi});
      }
      i = j;
    }
    if (nm) add(MeshProblem::non_manifold_edge, nm, nm_first, nm_where, nm_text);
    if (bad_orient) add(MeshProblem::inconsistent_orientation, bad_orient, orient_first, orient_where, orient_text);
  }
  {
    // Fans around each vertex: its faces joined through its two-face edges (orientation aside).
    // Compressed rows: the faces of each vertex (ascending), and the face pairs of its links.
    std::vector<int> face_offset(nv + 1, 0), link_offset(nv + 1, 0);
    for (int f = 0; f < nf; ++f) {
      const auto& t = mesh.triangles[f];
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      for (int v : t) ++face_offset[v + 1];
    }
    for (const auto& e : link_edges)
      for (int v : e) ++link_offset[v + 1];
    for (int v = 0; v < nv; ++v) {
      face_offset[v + 1] += face_offset[v];
      link_offset[v + 1] += link_offset[v];
    }
    std::vector<int> faces_of(face_offset[nv]);
    std::vector<std::pair<int, int>> links_of(link_offset[nv]);
    {
      std::vector<int> fill(face_offset.begin(), face_offset.end() - 1);
      for (int f = 0; f < nf; ++f) {
        const auto& t = mesh.triangles[f];
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
        for (int v : t) faces_of[fill[v]++] = f;  // ascending f within each row
      }
      std::vector<int> lfill(link_offset.begin(), link_offset.end() - 1);
      for (size_t l = 0; l < links.size(); ++l)
        for (int v : link_edges[l]) links_of[lfill[v]++] = links[l];
    }
    int count = 0, first = -1, first_fans = 0, first_degree = 0;
    DisjointSets sets;
    for (int v = 0; v < nv; ++v) {
      const int* faces = faces_of.data() + face_offset[v];
      const int degree = face_offset[v + 1] - face_offset[v];
      if (degree <= 1 || on_bad_edge[v]) continue;
      sets.reset(degree);
      auto local = [&](int f) { return static_cast<int>(std::lower_bound(faces, faces + degree, f) - faces); };
      for (int l = link_offset[v]; l < link_offset[v + 1]; ++l) sets.unite(local(links_of[l].first), local(links_of[l].second));
      int fans = 0;
      for (int i = 0; i < degree; ++i) fans += sets.find(i) == i;
      if (fans > 1) {
        if (first < 0) {
          first = v;
          first_fans = fans;
          first_degree = degree;
        }
        ++count;
      }
    }
    if (count)
      add(MeshProblem::non_manifold_vertex, count, first, mesh.positions[first],
          "vertex " + std::to_string(first) + " at " + format_point(mesh.positions[first]) + " is non-manifold: its " +
              std::to_string(first_degree) + " faces form " + std::to_string(first_fans) +
              " separate fans (pinched vertex)");
  }
  {
    // Parts as a user sees them: faces joined through shared vertices (a pinched vertex joins
    // two parts), degenerate faces left out.
    DisjointSets sets(nf);
    std::vector<int> first_face(nv, -1);
    std::vector<std::uint8_t> counted(nf, 0);
    for (int f = 0; f < nf; ++f) {
      const auto& t = mesh.triangles[f];
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      counted[f] = 1;
      for (int v : t) {
        if (first_face[v] < 0) first_face[v] = f;
        else sets.unite(first_face[v], f);
      }
    }
    std::vector<int> label(nf, -1), component(nf, -1);
    for (int f = 0; f < nf; ++f) {
      if (!counted[f]) continue;
      const int r = sets.find(f);
      if (label[r] < 0) label[r] = out.component_count++;
      component[f] = label[r];
    }
    if (expect_single_component && out.component_count > 1) {
      std::vector<int> size(out.component_count, 0);
      for (int c : component)
        if (c >= 0) ++size[c];
      int second = -1;
      for (int f = 0; f < nf && second < 0; ++f)
        if (component[f] == 1) second = f;
      add(MeshProblem::several_components, out.component_count, second, centroid(mesh, second),
          "has " + std::to_string(out.component_count) + " separate parts where one piece is expected; the second starts at " +
              face_text(mesh, second) + " at " + format_point(centroid(mesh, second)) + " (" + std::to_string(size[1]) +
              " faces, against " + std::to_string(size[0]) + " in the first)");
    }
  }
  {
    std::vector<int> order;
    for (int v = 0; v < nv; ++v)
      if (referenced[v]) order.push_back(v);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      const Vec3& p = mesh.positions[a];
      const Vec3& q = mesh.positions[b];
      if (p.x() != q.x()) return p.x() < q.x();
      if (p.y() != q.y()) return p.y() < q.y();
      if (p.z() != q.z()) return p.z() < q.z();
      return a < b;
    });
    for (size_t i = 0; i < order.size();) {
      size_t j = i;
      while (j < order.size() && mesh.positions[order[j]] == mesh.positions[order[i]]) ++j;
      if (j - i > 1) out.coincident_vertices += static_cast<int>(j - i);
      i = j;
    }
  }
  return out;
}

namespace {

std::string hint_for(MeshProblem problem) {
  switch (problem) {
    case MeshProblem::empty:
      return "the file holds no surface; check that it is complete and that the group is the right one";
    case MeshProblem::non_finite:
      return "fix or remove the vertex in the program that wrote the mesh; NaN cannot be repaired";
    case MeshProblem::bad_index: return "the file's indices are corrupt; re-export it";
    case MeshProblem::degenerate_face:
    case MeshProblem::zero_area_face:
      return "allow \"repair\": [\"drop_degenerate\"] for this piece in the scene, or remove the face";
    case MeshProblem::unreferenced_vertex:
      return "allow \"repair\": [\"drop_unreferenced\"] for this piece in the scene, or remove the vertex";
    case MeshProblem::non_manifold_edge:
    case MeshProblem::non_manifold_vertex:
      return "allow \"repair\": [\"split_nonmanifold\"] for this piece (duplicates the vertex per fan), or fix the mesh";
    case MeshProblem::inconsistent_orientation:
      return "allow \"repair\": [\"orient\"] for this piece in the scene (flips faces to agree), or fix the normals";
    case MeshProblem::several_components:
      return "allow \"repair\": [\"largest_component\"] for this piece, select one part with \"group\", or split the mesh into pieces";
  }
  return "";
}

[[noreturn]] void fail(const MeshFinding& finding, const std::string& what) {
  std::string message = what + ": " + finding.message;
  if (finding.count > 1 && finding.problem != MeshProblem::several_components)
    message += "; " + std::to_string(finding.count - 1) + " more like it";
  throw Error(ErrorCode::bad_mesh, message, hint_for(finding.problem));
}

// Removes faces where drop[f]; keeps the order of the rest.
int drop_faces(TriangleMesh& mesh, const std::vector<std::uint8_t>& drop) {
  int kept = 0;
  for (int f = 0; f < mesh.face_count(); ++f)
    if (!drop[f]) mesh.triangles[kept++] = mesh.triangles[f];
  const int dropped = mesh.face_count() - kept;
  mesh.triangles.resize(kept);
  return dropped;
}

// Removes vertices no face uses; keeps the order of the rest. Returns how many went.
int drop_unreferenced_vertices(TriangleMesh& mesh) {
  std::vector<int> remap(mesh.vertex_count(), -1);
  for (const auto& t : mesh.triangles)
    for (int v : t) remap[v] = 0;
  int next = 0;
  for (int v = 0; v < mesh.vertex_count(); ++v)
    if (remap[v] == 0) {
      mesh.positions[next] = mesh.positions[v];
      remap[v] = next++;
    }
  const int dropped = mesh.vertex_count() - next;
  mesh.positions.resize(next);
  for (auto& t : mesh.triangles)
    for (int& v : t) v = remap[v];
  return dropped;
}

// "1 face", "2 faces".
std::string count_of(int n, const std::string& noun) {
  if (n == 1) return "1 " + noun;
  const std::string vertex = "vertex";
  if (noun.size() >= vertex.size() && noun.compare(noun.size() - vertex.size(), vertex.size(), vertex) == 0)
    return std::to_string(n) + " " + noun.substr(0, noun.size() - 2) + "ices";
  return std::to_string(n) + " " + noun + "s";
}

bool allowed(const ValidateOptions& options, MeshRepair repair) {
  return std::find(options.repairs.begin(), options.repairs.end(), repair) != options.repairs.end();
}

}  // namespace

ValidateResult validate_mesh(const TriangleMesh& input, const ValidateOptions& options, const std::string& what) {
  ValidateResult result;
  result.inspection = inspect_mesh(input, options.expect_single_component, options.zero_area_ratio);
  const MeshInspection& first = result.inspection;
  for (MeshProblem p : {MeshProblem::empty, MeshProblem::non_finite, MeshProblem::bad_index})
    if (const MeshFinding* f = first.find(p)) fail(*f, what);

  TriangleMesh mesh = input;
  // 1. Degenerate and zero-area faces; vertices only they used go with them.
  if (first.has(MeshProblem::degenerate_face) || first.has(MeshProblem::zero_area_face)) {
    if (!allowed(options, MeshRepair::drop_degenerate))
      fail(*(first.has(MeshProblem::degenerate_face) ? first.find(MeshProblem::degenerate_face)
                                                     : first.find(MeshProblem::zero_area_face)),
           what);
    std::vector<std::uint8_t> drop(mesh.face_count(), 0);
    for (int f = 0; f < mesh.face_count(); ++f) {
      const auto& t = mesh.triangles[f];
      drop[f] = t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || is_zero_area(mesh, f, options.zero_area_ratio);
    }
    const int dropped = drop_faces(mesh, drop);
    result.repairs.push_back({MeshRepair::drop_degenerate, dropped,
                              "dropped " + count_of(dropped, "degenerate or zero-area face")});
    if (mesh.triangles.empty())
      throw Error(ErrorCode::bad_mesh, what + ": every face is degenerate, nothing is left after drop_degenerate",
                  "the file holds no surface; re-export it");
  }
  // 2. Vertices the input itself left unused.
  if (const MeshFinding* f = first.find(MeshProblem::unreferenced_vertex)) {
    if (!allowed(options, MeshRepair::drop_unreferenced)) fail(*f, what);
    result.repairs.push_back({MeshRepair::drop_unreferenced, f->count,
                              "dropped " + count_of(f->count, "vertex") + " that no face used"});
  }
  // 3. Non-manifold edges and vertices, orientation: one CGAL pass (orient_polygon_soup).
  // Re-inspect only when a repair changed the mesh.
  const MeshInspection now = result.repairs.empty() ? first : inspect_mesh(mesh, false, options.zero_area_ratio);
  const MeshFinding* nm_edge = now.find(MeshProblem::non_manifold_edge);
  const MeshFinding* nm_vertex = now.find(MeshProblem::non_manifold_vertex);
  const MeshFinding* orientation = now.find(MeshProblem::inconsistent_orientation);
  if (nm_edge && !allowed(options, MeshRepair::split_nonmanifold)) fail(*nm_edge, what);
  if (orientation && !allowed(options, MeshRepair::orient)) fail(*orientation, what);
  if (nm_vertex && !allowed(options, MeshRepair::split_nonmanifold)) fail(*nm_vertex, what);
  if (nm_edge || nm_vertex || orientation) {
    std::vector<std::uint8_t> reversed;
    std::vector<int> origin;
    const int added = orient_and_split_with_cgal(mesh, reversed, origin);
    // CGAL orients each component from a seed face of its choosing. Keep the input's
    // orientation wherever it was consistent: restore a wholly flipped component, and for a
    // mixed one keep the orientation most of its faces had.
    const std::vector<Half> halves = sorted_halfedges(mesh);
    int count = 0;
    const std::vector<int> component = face_components(mesh, halves, count);
    std::vector<int> size(count, 0), flipped(count, 0);
    for (int f = 0; f < mesh.face_count(); ++f) {
      ++size[component[f]];
      flipped[component[f]] += reversed[f];
    }
    int final_flips = 0, mixed = 0;
    for (int f = 0; f < mesh.face_count(); ++f) {
      const int c = component[f];
      const bool flip_back = 2 * flipped[c] > size[c];
      if (flip_back) {
        std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);
        reversed[f] ^= 1;
      }
      final_flips += reversed[f];
    }
    for (int c = 0; c < count; ++c) mixed += flipped[c] > 0 && flipped[c] < size[c];
    if (final_flips > 0 && !allowed(options, MeshRepair::orient)) {
      int f = 0;
      while (!reversed[f]) ++f;
      throw Error(ErrorCode::bad_mesh,
                  what + ": after splitting non-manifold vertices, " + std::to_string(final_flips) + " faces (the first " +
                      face_text(mesh, f) + " at " + format_point(centroid(mesh, f)) +
                      ") disagree in orientation with their neighbours",
                  hint_for(MeshProblem::inconsistent_orientation));
    }
    if (added > 0 && !allowed(options, MeshRepair::split_nonmanifold))
      throw Error(ErrorCode::bad_mesh,
                  what + ": the faces cannot be oriented consistently without duplicating " + std::to_string(added) +
                      " vertices (a non-orientable, Moebius-like part)",
                  hint_for(MeshProblem::non_manifold_vertex));
    if (added > 0)
      result.repairs.push_back({MeshRepair::split_nonmanifold, added,
                                "duplicated " + count_of(added, "vertex") + " to make " +
                                    count_of(nm_edge ? nm_edge->count : 0, "non-manifold edge") + " and " +
                                    count_of(nm_vertex ? nm_vertex->count : 0, "pinched vertex") + " manifold"});
    if (final_flips > 0)
      result.repairs.push_back({MeshRepair::orient, final_flips,
                                "flipped " + count_of(final_flips, "face") + " in " + count_of(mixed, "part") +
                                    " to orient them consistently"});
  }
  // 4. Components.
  if (options.expect_single_component) {
    const std::vector<Half> halves = sorted_halfedges(mesh);
    int count = 0;
    const std::vector<int> component = face_components(mesh, halves, count);
    if (count > 1) {
      if (!allowed(options, MeshRepair::largest_component)) {
        const MeshInspection again = inspect_mesh(mesh, true, options.zero_area_ratio);
        if (const MeshFinding* f = again.find(MeshProblem::several_components)) fail(*f, what);
        throw Error(ErrorCode::bad_mesh, what + ": has " + std::to_string(count) + " edge-connected components where one piece is expected",
                    hint_for(MeshProblem::several_components));
      }
      std::vector<int> size(count, 0);
      for (int c : component) ++size[c];
      const int keep = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());  // first of the largest
      std::vector<std::uint8_t> drop(mesh.face_count(), 0);
      for (int f = 0; f < mesh.face_count(); ++f) drop[f] = component[f] != keep;
      const int dropped = drop_faces(mesh, drop);
      result.repairs.push_back({MeshRepair::largest_component, count - 1,
                                "kept the largest of " + std::to_string(count) + " parts (" + count_of(size[keep], "face") +
                                    "), dropped " + count_of(dropped, "face") + " of the other " + std::to_string(count - 1)});
    }
  }
  drop_unreferenced_vertices(mesh);
  if (first.coincident_vertices > 0)
    result.warnings.push_back(std::to_string(first.coincident_vertices) +
                              " vertices lie exactly on another vertex without being joined to it (an unsewn seam, or "
                              "holes that touch)");
  result.topology = build_topology(mesh, what);
  result.mesh = std::move(mesh);
  return result;
}

}  // namespace pattern

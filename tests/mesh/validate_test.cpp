#include "pattern/mesh/validate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "pattern/error.h"
#include "pattern/io/import_mesh.h"
#include "pattern/mesh/generate.h"
#include "support/mesh_fixtures.h"
#include "pattern/mesh/mesh_info.h"
#include "support/run_tool.h"
#include "support/shared_meshes.h"

namespace pattern {
namespace {

using testing::octahedron;

// A square split into two triangles, shifted by `dx`.
TriangleMesh square(double dx = 0.0) {
  TriangleMesh m;
  m.positions = {{dx, 0, 0}, {dx + 1, 0, 0}, {dx + 1, 1, 0}, {dx, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TriangleMesh join(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const int n = a.vertex_count();
  m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  return m;
}

ValidateOptions allow(std::initializer_list<MeshRepair> repairs) {
  ValidateOptions o;
  o.repairs = repairs;
  return o;
}

// Expects validate_mesh to throw bad_mesh naming `what` and containing `parts`, with a hint
// containing `hint_part`.
void expect_rejected(const TriangleMesh& m, const ValidateOptions& o, std::initializer_list<std::string> parts,
                     const std::string& hint_part) {
  try {
    validate_mesh(m, o, "test.obj");
    ADD_FAILURE() << "validate_mesh accepted the mesh";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_mesh);
    EXPECT_EQ(e.message().rfind("test.obj: ", 0), 0u) << e.message();
    for (const auto& p : parts) EXPECT_NE(e.message().find(p), std::string::npos) << "'" << p << "' not in: " << e.message();
    EXPECT_NE(e.hint().find(hint_part), std::string::npos) << e.hint();
  }
}

TEST(validate_mesh, a_clean_closed_mesh_passes_unchanged_with_its_topology) {
  const TriangleMesh m = octahedron();
  const ValidateResult r = validate_mesh(m, {}, "octahedron");
  EXPECT_EQ(r.mesh.triangles, m.triangles);
  EXPECT_TRUE(r.repairs.empty());
  EXPECT_TRUE(r.inspection.findings.empty());
  EXPECT_EQ(r.topology.edge_count(), 12);
  EXPECT_TRUE(r.topology.boundary_loops.empty());
}

TEST(validate_mesh, a_single_triangle_is_a_valid_disk) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  const ValidateResult r = validate_mesh(m, {}, "one");
  EXPECT_EQ(r.topology.boundary_loops.size(), 1u);
  EXPECT_EQ(r.topology.euler_characteristic(3), 1);
}

TEST(validate_mesh, empty_and_faceless_meshes_are_rejected) {
  expect_rejected(TriangleMesh{}, {}, {"empty", "0 vertices"}, "no surface");
  TriangleMesh points;
  points.positions = {{0, 0, 0}, {1, 0, 0}};
  expect_rejected(points, allow({MeshRepair::drop_unreferenced}), {"empty", "0 faces"}, "no surface");
}

TEST(validate_mesh, nan_and_infinite_coordinates_are_rejected_naming_the_vertex) {
  TriangleMesh m = octahedron();
  m.positions[3].y() = std::numeric_limits<double>::quiet_NaN();
  m.positions[4].z() = std::numeric_limits<double>::infinity();
  expect_rejected(m, allow({MeshRepair::drop_degenerate}), {"vertex 3", "NaN or infinite", "1 more like it"}, "NaN");
}

TEST(validate_mesh, out_of_range_indices_are_rejected_naming_the_face) {
  TriangleMesh m = octahedron();
  m.triangles[5][1] = 6;
  expect_rejected(m, {}, {"face 5 (1, 6, 5)", "outside 0..5"}, "corrupt");
}

TEST(validate_mesh, degenerate_faces_are_rejected_or_dropped_when_allowed) {
  TriangleMesh m = octahedron();
  m.triangles.push_back({4, 4, 2});
  expect_rejected(m, {}, {"face 8 (4, 4, 2)", "repeats a vertex"}, "drop_degenerate");
  const ValidateResult r = validate_mesh(m, allow({MeshRepair::drop_degenerate}), "octahedron");
  EXPECT_EQ(r.mesh.face_count(), 8);
  ASSERT_EQ(r.repairs.size(), 1u);
  EXPECT_EQ(r.repairs[0].repair, MeshRepair::drop_degenerate);
  EXPECT_EQ(r.repairs[0].count, 1);
}

TEST(validate_mesh, zero_area_faces_are_found_by_collinear_corners) {
  TriangleMesh m = square();
  m.positions.push_back({0.5, 0, 0});  // on the edge 0-1
  m.triangles.push_back({0, 4, 1});
  expect_rejected(m, allow({MeshRepair::split_nonmanifold}), {"face 2 (0, 4, 1)", "zero area"}, "drop_degenerate");
  const ValidateResult r = validate_mesh(m, allow({MeshRepair::drop_degenerate}), "sq");
  EXPECT_EQ(r.mesh.face_count(), 2);
  EXPECT_EQ(r.mesh.vertex_count(), 4);  // vertex 4, used only by the dropped face, went with it
}

TEST(validate_mesh, unreferenced_vertices_are_rejected_or_dropped) {
  TriangleMesh m = square();
  m.positions.insert(m.positions.begin() + 1, Vec3(9, 9, 9));
  for (auto& t : m.triangles)
    for (int& v : t) v += v >= 1;
  expect_rejected(m, {}, {"vertex 1 at (9, 9, 9)", "belongs to no face"}, "drop_unreferenced");
  const ValidateResult r = validate_mesh(m, allow({MeshRepair::drop_unreferenced}), "sq");
  EXPECT_EQ(r.mesh.vertex_count(), 4);
  EXPECT_EQ(r.mesh.triangles, square().triangles);
}

TEST(validate_mesh, a_flipped_face_is_rejected_then_flipped_back_by_orient) {
  TriangleMesh m = octahedron();
  std::swap(m.triangles[6][0], m.triangles[6][1]);
  expect_rejected(m, {}, {"face 6", "same direction", "inconsistent orientation"}, "orient");
  const ValidateResult r = validate_mesh(m, allow({MeshRepair::orient}), "octahedron");
  ASSERT_EQ(r.repairs.size(), 1u);
  EXPECT_EQ(r.repairs[0].repair, MeshRepair::orient);
  EXPECT_EQ(r.repairs[0].count, 1);  // the majority's orientation is kept: only face 6 flips
  const TriangleMesh good = octahedron();
  for (int f = 0; f < 8; ++f) {
    if (f == 6) continue;
    EXPECT_EQ(r.mesh.triangles[f], good.triangles[f]);
  }
  // Face 6 now agrees with the outward octahedron (same cyclic order).
  const auto t = r.mesh.triangles[6], g = good.triangles[6];
  const bool same_cycle = (t == g) || (t == std::array<int, 3>{g[1], g[2], g[0]}) || (t == std::array<int, 3>{g[2], g[0], g[1]});
  EXPECT_TRUE(same_cycle);
}

TEST(validate_mesh, a_wholly_inverted_component_keeps_its_orientation) {
  // Consistent but inward-facing is not an error; split_nonmanifold must not flip it either.
  TriangleMesh m = octahedron();
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  TriangleMesh pinched = join(m, square(5.0));
  pinched.positions.push_back({1.0, 0.0, 3.0});
  pinched.positions.push_back({1.0, 1.0, 3.0});
  pinched.triangles.push_back({0, 10, 11});  // a fin touching the octahedron at vertex 0 only
  ValidateOptions o = allow({MeshRepair::split_nonmanifold});
  o.expect_single_component = false;
  const ValidateResult r = validate_mesh(pinched, o, "inverted");
  for (int f = 0; f < 8; ++f) EXPECT_EQ(r.mesh.triangles[f], m.triangles[f]);
}

TEST(validate_mesh, a_non_manifold_edge_is_rejected_then_split) {
  // Three triangles on the edge (0, 1): a fin.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  expect_rejected(m, {}, {"edge (0, 1)", "shared by 3 faces", "non-manifold edge"}, "split_nonmanifold");
  ValidateOptions o = allow({MeshRepair::split_nonmanifold, MeshRepair::orient});
  o.expect_single_component = false;
  const ValidateResult r = validate_mesh(m, o, "fin");
  EXPECT_GT(r.mesh.vertex_count(), 5);
  bool split = false;
  for (const auto& rep : r.repairs) split |= rep.repair == MeshRepair::split_nonmanifold && rep.count > 0;
  EXPECT_TRUE(split);
  EXPECT_FALSE(inspect_mesh(r.mesh).has(MeshProblem::non_manifold_edge));
}

TEST(validate_mesh, a_pinched_vertex_is_rejected_then_split_into_two_parts) {
  // Two triangles sharing only vertex 0.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  expect_rejected(m, {}, {"vertex 0 at (0, 0, 0)", "2 separate fans"}, "split_nonmanifold");
  // Split, it is two parts: one piece is expected, so that needs largest_component as well.
  expect_rejected(m, allow({MeshRepair::split_nonmanifold}), {"2 separate parts"}, "largest_component");
  const ValidateResult r = validate_mesh(m, allow({MeshRepair::split_nonmanifold, MeshRepair::largest_component}), "pinch");
  EXPECT_EQ(r.mesh.face_count(), 1);
  EXPECT_EQ(r.mesh.vertex_count(), 3);
  ASSERT_EQ(r.repairs.size(), 2u);
  EXPECT_EQ(r.repairs[0].summary, "duplicated 1 vertex to make 0 non-manifold edges and 1 pinched vertex manifold");
  EXPECT_EQ(r.repairs[1].summary, "kept the largest of 2 parts (1 face), dropped 1 face of the other 1");
}

TEST(validate_mesh, several_components_are_rejected_or_reduced_to_the_largest) {
  const TriangleMesh two = join(square(), octahedron());
  expect_rejected(two, {}, {"2 separate parts", "face 2"}, "largest_component");
  const ValidateResult r = validate_mesh(two, allow({MeshRepair::largest_component}), "two");
  EXPECT_EQ(r.mesh.face_count(), 8);
  EXPECT_EQ(r.mesh.vertex_count(), 6);
  EXPECT_EQ(r.topology.component_count, 1);
  ValidateOptions any;
  any.expect_single_component = false;
  EXPECT_EQ(validate_mesh(two, any, "two").topology.component_count, 2);
}

// A Moebius strip: no consistent orientation exists without cutting it.
TriangleMesh moebius(int n) {
  TriangleMesh m;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, w = 0.3 * std::cos(a / 2), h = 0.3 * std::sin(a / 2);
    const Vec3 c(std::cos(a), std::sin(a), 0), out(std::cos(a), std::sin(a), 0);
    m.positions.push_back(c + w * out + Vec3(0, 0, h));
    m.positions.push_back(c - w * out - Vec3(0, 0, h));
  }
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * i + 1;
    int c = 2 * (i + 1), d = 2 * (i + 1) + 1;
    if (i == n - 1) {  // the half twist: the strip closes onto itself upside down
      c = 1;
      d = 0;
    }
    m.triangles.push_back({a, b, d});
    m.triangles.push_back({a, d, c});
  }
  return m;
}

TEST(validate_mesh, a_moebius_strip_cannot_be_oriented_without_splitting) {
  const TriangleMesh m = moebius(24);
  expect_rejected(m, allow({MeshRepair::orient}), {}, "");
  const ValidateResult r = validate_mesh(m, allow({MeshRepair::orient, MeshRepair::split_nonmanifold}), "moebius");
  EXPECT_GT(r.mesh.vertex_count(), m.vertex_count());
  EXPECT_EQ(r.topology.component_count, 1);
}

TEST(validate_mesh, repairs_are_deterministic) {
  TriangleMesh m = join(moebius(16), octahedron());
  m.triangles.push_back({0, 0, 1});
  const ValidateOptions o = allow({MeshRepair::drop_degenerate, MeshRepair::orient, MeshRepair::split_nonmanifold,
                                   MeshRepair::largest_component});
  const ValidateResult a = validate_mesh(m, o, "m"), b = validate_mesh(m, o, "m");
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
}

TEST(validate_mesh, generated_tube_validates_with_two_boundary_loops) {
  const TriangleMesh tube = make_cylinder_tube({});
  const ValidateResult r = validate_mesh(tube, {}, "tube");
  EXPECT_EQ(r.topology.boundary_loops.size(), 2u);
  EXPECT_EQ(r.inspection.coincident_vertices, 0);
  // The cut-open tube has coincident, unjoined vertices along its cut: valid, with a warning.
  const ValidateResult cut = validate_mesh(make_cylinder_cut_open({}), {}, "cut");
  EXPECT_EQ(cut.topology.boundary_loops.size(), 1u);
  EXPECT_GT(cut.inspection.coincident_vertices, 0);
  EXPECT_EQ(cut.warnings.size(), 1u);
}

TEST(repair_names, parse_every_name_the_scene_may_use) {
  for (const char* name : {"drop_degenerate", "orient", "split_nonmanifold", "largest_component", "drop_unreferenced"}) {
    const auto r = parse_mesh_repair(name);
    ASSERT_TRUE(r) << name;
    EXPECT_EQ(to_string(*r), name);
  }
  EXPECT_FALSE(parse_mesh_repair("fill_holes"));
}

// --- The broken shared meshes: each gets a precise error, or an explicit repair -------------

ValidateResult validate_file(const std::filesystem::path& path, const ValidateOptions& o,
                             const ImportOptions& io = {}) {
  return validate_mesh(import_mesh(path, io).mesh, o, path.filename().string());
}

TEST(validate_shared, pig_stl_is_rejected_for_pinched_vertices_and_repaired_by_splitting) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "cgal/pig.stl");
  const TriangleMesh m = import_mesh(path).mesh;
  const MeshInspection in = inspect_mesh(m);
  ASSERT_TRUE(in.has(MeshProblem::non_manifold_vertex));
  EXPECT_EQ(in.find(MeshProblem::non_manifold_vertex)->count, 421);  // SOURCES.md
  expect_rejected(m, {}, {"vertex 90", "non-manifold"}, "split_nonmanifold");
  const ValidateResult r =
      validate_mesh(m, allow({MeshRepair::split_nonmanifold, MeshRepair::orient, MeshRepair::largest_component}), "pig");
  EXPECT_FALSE(r.repairs.empty());
  EXPECT_EQ(r.topology.component_count, 1);
}

TEST(validate_shared, spider_stl_has_56_degenerate_faces_and_18_parts) {
  for (const char* file : {"assimp/Spider_ascii.stl", "assimp/Spider_binary.stl", "assimp/spider.fbx"}) {
    PATTERN_SHARED_MESH_OR_SKIP(path, file);
    const TriangleMesh m = import_mesh(path).mesh;
    expect_rejected(m, {}, {"repeats a vertex", "55 more like it"}, "drop_degenerate");
    ValidateOptions o = allow({MeshRepair::drop_degenerate, MeshRepair::orient, MeshRepair::split_nonmanifold});
    o.expect_single_component = false;
    const ValidateResult r = validate_mesh(m, o, file);
    ASSERT_FALSE(r.repairs.empty());
    EXPECT_EQ(r.repairs[0].repair, MeshRepair::drop_degenerate);
    EXPECT_EQ(r.repairs[0].count, 56);
    EXPECT_EQ(r.mesh.face_count(), 1312);  // SOURCES.md, after dropping degenerates
    EXPECT_EQ(r.mesh.vertex_count(), 722);
    const MeshInfo info = mesh_info(r.mesh);
    EXPECT_EQ(info.components, 18);  // SOURCES.md: 18 parts, 6 loops
    ASSERT_TRUE(info.boundary_loops);
    EXPECT_EQ(*info.boundary_loops, 6);
    ASSERT_EQ(r.repairs.size(), 2u);
    EXPECT_EQ(r.repairs[1].summary, "flipped 4 faces in 2 parts to orient them consistently");
  }
}

TEST(validate_shared, wuson_off_is_rejected_for_its_12_pinched_vertices) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "assimp/Wuson.off");
  const TriangleMesh m = import_mesh(path).mesh;
  EXPECT_EQ(inspect_mesh(m).find(MeshProblem::non_manifold_vertex)->count, 12);
  EXPECT_EQ(inspect_mesh(m).component_count, 179);
  expect_rejected(m, {}, {"vertex 170", "pinched"}, "split_nonmanifold");
  const ValidateResult r = validate_mesh(
      m, allow({MeshRepair::split_nonmanifold, MeshRepair::orient, MeshRepair::largest_component}), "wuson");
  EXPECT_EQ(r.topology.component_count, 1);
}

TEST(validate_shared, sphere_with_hole_stl_has_two_pinched_vertices) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "assimp/sphereWithHole.stl");
  const TriangleMesh m = import_mesh(path).mesh;
  EXPECT_EQ(inspect_mesh(m).find(MeshProblem::non_manifold_vertex)->count, 2);
  expect_rejected(m, {}, {"vertex 0 at (1.5, 1.5, 0)"}, "split_nonmanifold");
  const ValidateResult r = validate_mesh(m, allow({MeshRepair::split_nonmanifold}), "sphere");
  EXPECT_EQ(r.mesh.vertex_count(), 148);
  EXPECT_EQ(r.topology.component_count, 1);
}

TEST(validate_shared, elephant_as_indexed_is_valid_with_a_warning_but_welded_is_pinched) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "cgal/elephant-with-holes.off");
  const ValidateResult r = validate_file(path, {});
  EXPECT_EQ(r.topology.boundary_loops.size(), 106u);
  EXPECT_EQ(r.inspection.coincident_vertices, 130);  // 65 pairs where holes touch
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("130 vertices"), std::string::npos);
  ImportOptions weld;
  weld.weld = WeldPolicy::by_position;
  const TriangleMesh welded = import_mesh(path, weld).mesh;
  EXPECT_EQ(inspect_mesh(welded).find(MeshProblem::non_manifold_vertex)->count, 65);
  expect_rejected(welded, {}, {"pinched"}, "split_nonmanifold");
}

TEST(validate_shared, milk_truck_glb_is_rejected_for_pinched_vertices) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "trimesh/CesiumMilkTruck.glb");
  const TriangleMesh m = import_mesh(path).mesh;
  EXPECT_EQ(inspect_mesh(m).find(MeshProblem::non_manifold_vertex)->count, 2);
  expect_rejected(m, {}, {"non-manifold"}, "split_nonmanifold");
}

}  // namespace
}  // namespace pattern

// --- The mesh.validate stage, through `pattern run --only` -------------------------------

namespace pattern {
namespace {

struct StageRun {
  int exit_code = -1;
  std::string err;
  nlohmann::json report;
};

StageRun run_validate_scene(const testing::TempDir& dir, const std::string& mesh_text, const std::string& piece_extra,
                            const std::string& scene_extra = "") {
  {
    std::ofstream(dir / "m.off") << mesh_text;
    std::ofstream(dir / "scene.json") << "{\"units\": \"mm\", \"pieces\": [{\"name\": \"p\", \"mesh\": \"m.off\"" << piece_extra
                                      << "}]" << scene_extra << "}";
  }
  const auto run = testing::run_tool(
      {"run", (dir / "scene.json").string(), "--only", "mesh.validate", "--json", "-q", "-o", (dir / "out").string()});
  StageRun r;
  r.exit_code = run.exit_code;
  r.err = run.err;
  if (run.exit_code == 0) r.report = nlohmann::json::parse(run.out);
  return r;
}

// Two triangles meeting at one vertex only.
const char* bowtie_off = "OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n3 0 1 2\n3 0 3 4\n";

TEST(mesh_validate_stage, a_defect_stops_the_run_naming_piece_element_and_repair) {
  testing::TempDir dir;
  const StageRun r = run_validate_scene(dir, bowtie_off, "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("mesh.validate: piece 'p'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vertex 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("split_nonmanifold"), std::string::npos) << r.err;
}

TEST(mesh_validate_stage, allowed_repairs_run_and_are_reported) {
  testing::TempDir dir;
  const StageRun r = run_validate_scene(dir, bowtie_off, ", \"repair\": [\"split_nonmanifold\", \"largest_component\"]");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json& v = r.report["pieces"]["p"]["validate"];
  EXPECT_EQ(v["faces"], 1);
  EXPECT_EQ(v["vertices"], 3);
  EXPECT_EQ(v["boundary_loops"], 1);
  ASSERT_EQ(v["repairs"].size(), 2u);
  EXPECT_EQ(v["repairs"][0]["repair"], "split_nonmanifold");
  EXPECT_EQ(v["repairs"][1]["repair"], "largest_component");
  bool warned = false;
  for (const auto& stage : r.report["stages"])
    if (stage["name"] == "mesh.validate")
      for (const auto& w : stage["warnings"]) warned |= w.get<std::string>().find("repaired") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(mesh_validate_stage, single_component_can_be_turned_off_in_the_validate_section) {
  testing::TempDir dir;
  const StageRun r = run_validate_scene(dir, bowtie_off, ", \"repair\": [\"split_nonmanifold\"]",
                                        ", \"validate\": {\"single_component\": false}");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.report["pieces"]["p"]["validate"]["components"], 2);
  EXPECT_FALSE(r.report["pieces"]["p"]["validate"].contains("genus"));
}

}  // namespace
}  // namespace pattern

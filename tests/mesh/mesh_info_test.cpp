#include "pattern/mesh/mesh_info.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "pattern/mesh/generate.h"
#include "support/run_tool.h"
#include "support/shared_meshes.h"

namespace pattern {
namespace {

// A torus grid of n x m quads, each split in two: closed, genus 1.
TriangleMesh torus(int n, int m, double R = 3.0, double r = 1.0) {
  TriangleMesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.positions.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

TEST(mesh_info, torus_has_genus_one_and_no_boundary) {
  const MeshInfo info = mesh_info(torus(12, 8));
  EXPECT_TRUE(info.manifold);
  EXPECT_EQ(info.vertices, 96);
  EXPECT_EQ(info.faces, 192);
  EXPECT_EQ(info.edges, 288);
  ASSERT_TRUE(info.genus);
  EXPECT_EQ(*info.genus, 1);
  EXPECT_EQ(*info.boundary_loops, 0);
  ASSERT_EQ(info.component_info.size(), 1u);
  EXPECT_EQ(info.component_info[0].euler_characteristic, 0);
}

TEST(mesh_info, two_components_have_their_own_genus_and_no_overall_genus) {
  TriangleMesh a = torus(8, 6);
  const TriangleMesh b = make_cylinder_tube({});
  const int n = a.vertex_count();
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  const MeshInfo info = mesh_info(a);
  EXPECT_EQ(info.components, 2);
  EXPECT_FALSE(info.genus);
  ASSERT_EQ(info.component_info.size(), 2u);
  EXPECT_EQ(info.component_info[0].genus, 1);
  EXPECT_EQ(info.component_info[0].boundary_loops, 0);
  EXPECT_EQ(info.component_info[1].genus, 0);
  EXPECT_EQ(info.component_info[1].boundary_loops, 2);
}

TEST(mesh_info, edge_length_statistics_of_a_right_triangle) {
  TriangleMesh t;
  t.positions = {{0, 0, 0}, {3, 0, 0}, {0, 4, 0}};
  t.triangles = {{0, 1, 2}};
  const MeshInfo info = mesh_info(t);
  EXPECT_EQ(info.edge_lengths.count, 3);
  EXPECT_DOUBLE_EQ(info.edge_lengths.min, 3.0);
  EXPECT_DOUBLE_EQ(info.edge_lengths.max, 5.0);
  EXPECT_DOUBLE_EQ(info.edge_lengths.mean, 4.0);
  EXPECT_NEAR(info.edge_lengths.stddev, std::sqrt(2.0 / 3.0), 1e-15);
  EXPECT_DOUBLE_EQ(info.area, 6.0);
  EXPECT_EQ(info.box->max, Vec3(3, 4, 0));
  EXPECT_EQ(*info.boundary_loops, 1);
  EXPECT_EQ(*info.genus, 0);
}

TEST(mesh_info, cylinder_tube_matches_its_generator) {
  CylinderSpec spec;
  spec.radius = 50;
  spec.height = 100;
  const MeshInfo info = mesh_info(make_cylinder_tube(spec));
  EXPECT_EQ(*info.boundary_loops, 2);
  EXPECT_EQ(*info.genus, 0);
  EXPECT_NEAR(info.box->max.z() - info.box->min.z(), 100.0, 1e-9);
  EXPECT_NEAR(info.box->max.x(), 50.0, 1e-9);
  // Inscribed polygon: area a little below the cylinder's 2 pi r h.
  EXPECT_LT(info.area, 2 * M_PI * 50 * 100);
  EXPECT_GT(info.area, 0.98 * 2 * M_PI * 50 * 100);
}

TEST(mesh_info, broken_meshes_are_described_not_thrown) {
  TriangleMesh t;
  t.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  t.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {2, 2, 3}};
  const MeshInfo info = mesh_info(t);
  EXPECT_FALSE(info.manifold);
  EXPECT_FALSE(info.boundary_loops);
  EXPECT_EQ(info.edges, 7);
  ASSERT_GE(info.problems.size(), 2u);
  EXPECT_EQ(info.problems[0].problem, MeshProblem::degenerate_face);
  EXPECT_EQ(info.problems[1].problem, MeshProblem::non_manifold_edge);
  const nlohmann::json j = to_json(info);
  EXPECT_EQ(j["problems"][1]["problem"], "non_manifold_edge");
  EXPECT_FALSE(j.contains("genus"));
}

TEST(mesh_info, json_carries_numbers_as_numbers) {
  const nlohmann::json j = to_json(mesh_info(torus(6, 4)));
  EXPECT_TRUE(j["vertices"].is_number_integer());
  EXPECT_EQ(j["genus"], 1);
  EXPECT_TRUE(j["edge_length"]["mean"].is_number_float());
  EXPECT_TRUE(j["bounding_box"]["size"][0].is_number());
  EXPECT_TRUE(j["problems"].empty());
}

TEST(mesh_info, nan_coordinates_leave_out_the_box_and_lengths) {
  TriangleMesh t;
  t.positions = {{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}};
  t.triangles = {{0, 1, 2}};
  const MeshInfo info = mesh_info(t);
  EXPECT_FALSE(info.box);
  EXPECT_EQ(info.edge_lengths.count, 0);
  ASSERT_FALSE(info.problems.empty());
  EXPECT_EQ(info.problems[0].problem, MeshProblem::non_finite);
  EXPECT_NO_THROW(to_json(info).dump());
}

}  // namespace
}  // namespace pattern

// --- `pattern info` ---------------------------------------------------------------------

namespace pattern {
namespace {

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

const char* quad_obj = "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\ng sheet\nf 1 2 3 4\n";

TEST(info_command, prints_json_figures_and_exits_zero_for_a_clean_mesh) {
  testing::TempDir dir;
  write_file(dir / "quad.obj", quad_obj);
  const auto run = testing::run_tool({"info", (dir / "quad.obj").string(), "--json", "--unit", "cm"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["vertices"], 4);
  EXPECT_EQ(j["faces"], 2);
  EXPECT_EQ(j["boundary_loops"], 1);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["components"], 1);
  EXPECT_DOUBLE_EQ(j["bounding_box"]["size"][0].get<double>(), 20.0);  // 2 cm in mm
  EXPECT_DOUBLE_EQ(j["edge_length"]["max"].get<double>(), std::sqrt(500.0));
  EXPECT_EQ(j["import"]["triangulated_polygons"], 1);
  EXPECT_EQ(j["import"]["groups"][0], "sheet");
  const auto text = testing::run_tool({"info", (dir / "quad.obj").string()});
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("boundary loops 1, genus 0"), std::string::npos) << text.out;
}

TEST(info_command, broken_meshes_exit_two_with_the_problem_on_stderr) {
  testing::TempDir dir;
  write_file(dir / "fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0.5 1 0\n0.5 -1 0\n0.5 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  const auto fin = testing::run_tool({"info", (dir / "fin.off").string(), "--json"});
  EXPECT_EQ(fin.exit_code, 2);
  EXPECT_NE(fin.err.find("edge (0, 1)"), std::string::npos) << fin.err;
  EXPECT_EQ(nlohmann::json::parse(fin.out)["problems"][0]["problem"], "non_manifold_edge");

  std::string stl(80, ' ');
  stl += std::string("\x0a\x00\x00\x00", 4) + std::string(100, '\0');  // claims 10 triangles, holds 2
  write_file(dir / "cut.stl", stl);
  const auto cut = testing::run_tool({"info", (dir / "cut.stl").string()});
  EXPECT_EQ(cut.exit_code, 2);
  EXPECT_NE(cut.err.find("cut.stl"), std::string::npos) << cut.err;

  write_file(dir / "empty.ply", "");
  const auto empty = testing::run_tool({"info", (dir / "empty.ply").string()});
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("empty"), std::string::npos) << empty.err;

  write_file(dir / "quad.obj", quad_obj);
  const auto group = testing::run_tool({"info", (dir / "quad.obj").string(), "--group", "sleeve"});
  EXPECT_EQ(group.exit_code, 2);
  EXPECT_NE(group.err.find("'sheet'"), std::string::npos) << group.err;

  const auto unit = testing::run_tool({"info", (dir / "quad.obj").string(), "--unit", "inch"});
  EXPECT_EQ(unit.exit_code, 2);

  const auto missing = testing::run_tool({"info", (dir / "absent.obj").string()});
  EXPECT_EQ(missing.exit_code, 1);  // io_failed
  EXPECT_NE(missing.err.find("no such file"), std::string::npos) << missing.err;
}

TEST(info_command, the_broken_shared_meshes_never_crash_the_tool) {
  for (const char* file : {"cgal/pig.stl", "assimp/Wuson.off", "assimp/Spider_ascii.stl", "assimp/Spider_binary.stl",
                           "assimp/spider.fbx", "assimp/sphereWithHole.stl", "trimesh/CesiumMilkTruck.glb"}) {
    PATTERN_SHARED_MESH_OR_SKIP(path, file);
    const auto run = testing::run_tool({"info", path.string(), "--json"});
    EXPECT_EQ(run.signal, 0) << file;
    EXPECT_EQ(run.exit_code, 2) << file << ": " << run.err;
    EXPECT_NO_THROW(nlohmann::json::parse(run.out)) << file;
  }
  PATTERN_SHARED_MESH_OR_SKIP(elephant, "cgal/elephant-with-holes.off");
  const auto run = testing::run_tool({"info", elephant.string(), "--json"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["coincident_vertices"], 130);
  EXPECT_EQ(testing::run_tool({"info", elephant.string(), "--weld", "position"}).exit_code, 2);
}

TEST(info_command, makehuman_body_group_in_decimetres) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "mpfb2/makehuman_base_hm08.obj");
  const auto run = testing::run_tool({"info", path.string(), "--group", "body", "--unit", "dm", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["vertices"], 13380);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["boundary_loops"], 0);
  EXPECT_GT(j["bounding_box"]["size"][1].get<double>(), 1600.0);
}

}  // namespace
}  // namespace pattern

// Bad meshes: the broken files of ../shared/meshes and generated ones (non-manifold, flipped,
// NaN, empty, truncated, wrong extension, no faces, ...), each named by a one-piece scene and
// run with `pattern run`.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

#include "robustness/bad_input.h"
#include "support/shared_meshes.h"

namespace pattern::robustness {
namespace {

// Little-endian binary STL: an 80-byte header, a face count (which may lie), and the triangles.
std::string binary_stl(std::uint32_t claimed, const std::vector<std::array<float, 9>>& triangles) {
  std::string s(80, ' ');
  s.append(reinterpret_cast<const char*>(&claimed), 4);
  for (const auto& t : triangles) {
    const float normal[3] = {0, 0, 1};
    s.append(reinterpret_cast<const char*>(normal), 12);
    s.append(reinterpret_cast<const char*>(t.data()), 36);
    s.append(2, '\0');
  }
  return s;
}

const std::string quad = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
const std::string ply_header =
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

struct MeshCase {
  std::string name;
  std::string file;   // its file name (the extension picks the reader)
  std::string bytes;
  std::string expected;  // empty: any error message (the failing stage is not built yet)
  std::vector<int> exit_codes = {2};
};

std::vector<MeshCase> generated_cases() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::string fbx_head;
  if (const auto box = pattern::testing::shared_mesh("assimp/box.fbx"); !box.empty())
    fbx_head = pattern::testing::read_file(box).substr(0, 3000);
  else
    fbx_head = "Kaydara FBX Binary  " + std::string(40, '\0');
  return {
      {"empty_file", "empty.obj", "", "the file is empty"},
      {"zero_faces", "vertices_only.obj", quad, "holds no triangles"},
      {"only_lines", "lines_only.obj", quad + "l 1 2\nl 2 3\n", "holds no triangles"},
      {"nan_coordinate", "nan.obj", quad + "v nan 0 0\nf 1 2 3\nf 2 4 3\nf 2 5 4\n", "non-finite coordinate 'nan'"},
      {"overflowing_coordinate", "inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1e999 1 0\nf 1 2 3\nf 2 4 3\n", "'1e999'"},
      {"index_out_of_range", "index.obj", quad + "f 1 2 3\nf 2 4 9\n", "refers to vertex 9"},
      {"index_zero", "index0.obj", quad + "f 0 1 2\n", "is not a vertex index"},
      {"negative_index_out_of_range", "negindex.obj", quad + "f -1 -2 -9\n", "refers to vertex -9"},
      {"non_manifold_edge", "nm_edge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0.5 0.5 1\nv 0.5 0.5 -1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n",
       "non-manifold"},
      {"non_manifold_vertex", "bowtie.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n",
       "separate fans"},
      {"flipped_face", "flipped.obj", quad + "f 1 2 3\nf 2 3 4\n", "inconsistent orientation"},
      {"degenerate_face", "degenerate.obj", quad + "f 1 2 3\nf 2 2 4\n", "repeats a vertex"},
      {"zero_area_face", "zero_area.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 4\nf 1 2 3\n", "has zero area"},
      {"unreferenced_vertex", "unreferenced.obj", quad + "v 9 9 9\nf 1 2 3\nf 2 4 3\n", "belongs to no face"},
      {"two_components", "two_parts.obj", quad + "v 5 5 5\nv 6 5 5\nv 5 6 5\nf 1 2 3\nf 2 4 3\nf 5 6 7\n", "2 separate parts"},
      {"text_garbage", "garbage.obj", std::string("hello world\nnot a mesh\n\0\1\2", 26), "not a text OBJ file"},
      {"off_bad_header", "bad_header.off", "OFX\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "not 'OFF'"},
      {"off_huge_counts", "huge.off", "OFF\n2000000000 2000000000 0\n0 0 0\n", "claims 2000000000 vertices"},
      {"off_truncated", "truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n", "ends after 2 of 4 vertices"},
      {"ply_huge_count", "huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + std::string(12, '\0'),
       "claims 2000000000 items"},
      {"ply_truncated_binary", "truncated.ply", ply_header + std::string(14, '\0'), "the binary data ends"},
      {"stl_truncated_binary", "truncated.stl", binary_stl(100, {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, 0, 1, 0}}),
       "truncated.stl"},
      {"stl_zero_faces", "zero.stl", binary_stl(0, {}), "no facets"},
      {"stl_nan_binary", "nan.stl", binary_stl(1, {{nan, 0, 0, 1, 0, 0, 0, 1, 0}}), "non-finite coordinate"},
      {"stl_ascii_without_vertices", "novertex.stl", "solid x\nfacet normal 0 0 1\nouter loop\nendloop\nendfacet\nendsolid x\n",
       "novertex.stl"},
      {"gltf_truncated_json", "cut.gltf", "{\"asset\": ", "cut.gltf"},
      {"glb_bad_magic", "magic.glb", std::string("glTX\2\0\0\0\x20\0\0\0", 12) + std::string(20, '\0'), "magic.glb"},
      {"fbx_truncated", "cut.fbx", fbx_head, "cut.fbx"},
      {"dae_truncated_xml", "cut.dae", "<?xml version=\"1.0\"?><COLLADA><library_geometries><geometry><mesh>", "malformed XML"},
      {"three_ds_garbage", "bad.3ds", std::string("\x4d\x4d\xff\xff\xff\x7f", 6) + std::string(20, '\0'), "bad.3ds"},
      {"wrong_extension", "stl_inside.obj", binary_stl(1, {{0, 0, 0, 1, 0, 0, 0, 1, 0}}), "not a text OBJ file"},
      {"unknown_extension", "points.xyz", "0 0 0\n1 0 0\n", "unknown mesh extension '.xyz'"},
      {"no_extension", "mesh", quad + "f 1 2 3\n", "unknown mesh extension ''"},
      // Passes validation; a closed surface cannot lie flat without a cut, so a later stage must
      // refuse it rather than write a pattern with flipped triangles.
      {"closed_tetrahedron", "tetra.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n", "", {1, 2}},
  };
}

void PrintTo(const MeshCase& c, std::ostream* os) { *os << c.name; }

class bad_generated_mesh : public ::testing::TestWithParam<MeshCase> {};

TEST_P(bad_generated_mesh, is_refused_with_a_message_naming_the_problem_and_no_output) {
  const MeshCase& c = GetParam();
  pattern::testing::TempDir dir;
  write_bytes(dir / c.file, c.bytes);
  const fs::path scene = dir / "scene.json";
  write_bytes(scene, one_piece_scene(dir / c.file));
  expect_refused({c.name, {"run"}, c.expected.empty() ? "pattern: error" : c.expected, c.exit_codes}, scene, dir.path());
}

INSTANTIATE_TEST_SUITE_P(corpus, bad_generated_mesh, ::testing::ValuesIn(generated_cases()),
                         [](const ::testing::TestParamInfo<MeshCase>& info) { return info.param.name; });

struct SharedCase {
  const char* name;
  const char* relative;  // under ../shared/meshes
  const char* expected;
  std::vector<int> exit_codes = {2};
};

const SharedCase shared_cases[] = {
    {"pig_stl_pinched_vertices", "cgal/pig.stl", "is non-manifold"},
    {"wuson_off_pinched_vertices", "assimp/Wuson.off", "is non-manifold"},
    {"spider_ascii_stl_degenerate_faces", "assimp/Spider_ascii.stl", "repeats a vertex"},
    {"spider_binary_stl_degenerate_faces", "assimp/Spider_binary.stl", "repeats a vertex"},
    {"spider_fbx_degenerate_faces", "assimp/spider.fbx", "repeats a vertex"},
    {"sphere_with_hole_stl_pinched_vertices", "assimp/sphereWithHole.stl", "is non-manifold"},
    {"mask_cone_off_two_parts", "cgal/mask_cone.off", "2 separate parts"},
    // Valid as indexed (holes touch at duplicated vertices), but with 3 handles: the flattening
    // refuses it before the solve runs.
    {"elephant_with_106_holes", "cgal/elephant-with-holes.off", "the piece has genus 3"},
};

void PrintTo(const SharedCase& c, std::ostream* os) { *os << c.name; }

class bad_shared_mesh : public ::testing::TestWithParam<SharedCase> {};

TEST_P(bad_shared_mesh, is_refused_with_a_message_naming_the_problem_and_no_output) {
  const SharedCase& c = GetParam();
  PATTERN_SHARED_MESH_OR_SKIP(mesh, c.relative);
  pattern::testing::TempDir dir;
  const fs::path scene = dir / "scene.json";
  write_bytes(scene, one_piece_scene(mesh));
  expect_refused({c.name, {"run"}, c.expected, c.exit_codes}, scene, dir.path());
}

INSTANTIATE_TEST_SUITE_P(corpus, bad_shared_mesh, ::testing::ValuesIn(shared_cases),
                         [](const ::testing::TestParamInfo<SharedCase>& info) { return std::string(info.param.name); });

// The message must also say which element is wrong, not just that something is.
TEST(bad_mesh_message, names_the_element_and_the_repair_that_fixes_it) {
  pattern::testing::TempDir dir;
  write_bytes(dir / "flipped.obj", quad + "f 1 2 3\nf 2 3 4\n");
  write_bytes(dir / "scene.json", one_piece_scene(dir / "flipped.obj"));
  const auto run = pattern::testing::run_tool({"run", (dir / "scene.json").string(), "--output", (dir / "out").string(), "-q"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("face 0"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("edge (1, 2)"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("\"orient\""), std::string::npos) << run.err;
}

// A single triangle is not broken: it is already flat, and its pattern is itself.
TEST(edge_case_mesh, single_triangle_is_its_own_pattern) {
  pattern::testing::TempDir dir;
  write_bytes(dir / "one.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3\n");
  write_bytes(dir / "scene.json", one_piece_scene(dir / "one.obj"));
  const auto run = pattern::testing::run_tool({"run", (dir / "scene.json").string(), "--output", (dir / "out").string(), "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto report = nlohmann::json::parse(pattern::testing::read_file(dir / "out" / "report.json"));
  ASSERT_TRUE(report["pieces"]["p"]["flatten"]["E_L"].is_number()) << report.dump(1);
  EXPECT_LT(report["pieces"]["p"]["flatten"]["E_L"].get<double>(), 1e-12);
  EXPECT_TRUE(report["pieces"]["p"]["flatten"]["validity"]["valid"].get<bool>());
}

// A little-endian binary PLY of two triangles (a unit square), whole: the control case.
std::string binary_ply_square() {
  const float positions[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  const std::int32_t faces[2][3] = {{0, 1, 2}, {1, 3, 2}};
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  s.append(reinterpret_cast<const char*>(positions), sizeof positions);
  for (const auto& f : faces) {
    s.push_back(3);
    s.append(reinterpret_cast<const char*>(f), sizeof f);
  }
  return s;
}

// assimp 5.2.4's PLY reader, which `pattern info --reader assimp` uses, died with SIGSEGV on a
// binary PLY whose 'end_header' line was lost, also when a comment still mentions end_header (what
// fuzz_import found), and looped for good on such a header with no body. Each must be refused with
// a message, while a whole PLY still reads through assimp, also when a comment mentions end_header.
TEST(bad_mesh_assimp_reader, a_ply_without_end_header_is_refused_not_a_crash_or_a_hang) {
  pattern::testing::TempDir dir;
  const std::string good = binary_ply_square();
  std::string no_end_header = good;
  no_end_header.erase(no_end_header.find("end_header\n"), 11);
  const std::string header_only = no_end_header.substr(0, no_end_header.find("vertex_indices\n") + 15);
  std::string mentioned_in_a_comment = no_end_header;
  mentioned_in_a_comment.insert(mentioned_in_a_comment.find("element"), "comment no end_header below\n");
  std::string good_with_comment = good;
  good_with_comment.insert(good_with_comment.find("element"), "comment end_header is here\n");
  write_bytes(dir / "good.ply", good);
  write_bytes(dir / "good_with_comment.ply", good_with_comment);

  for (const std::string file : {"good.ply", "good_with_comment.ply"}) {
    SCOPED_TRACE(file);
    const auto whole = pattern::testing::run_tool({"info", (dir / file).string(), "--reader", "assimp", "--json"},
                                                  std::chrono::seconds(60), dir.path());
    ASSERT_EQ(whole.exit_code, 0) << whole.err;
    const auto info = nlohmann::json::parse(whole.out);
    EXPECT_EQ(info["faces"], 2) << whole.out;
    EXPECT_NE(info["import"]["reader"].get<std::string>().find("assimp"), std::string::npos) << whole.out;
  }

  const std::array<std::array<std::string, 3>, 3> cases = {{
      {"no_end_header.ply", no_end_header, "no 'end_header' line"},
      {"header_only.ply", header_only, "no 'end_header' line"},
      {"end_header_in_a_comment.ply", mentioned_in_a_comment, "no 'end_header' line"},
  }};
  for (const auto& [file, bytes, expected] : cases) {
    SCOPED_TRACE(file);
    write_bytes(dir / file, bytes);
    const auto run = pattern::testing::run_tool({"info", (dir / file).string(), "--reader", "assimp"},
                                                std::chrono::seconds(60), dir.path());
    EXPECT_FALSE(run.timed_out) << "the tool hung (killed after 60 s)";
    EXPECT_EQ(run.signal, 0) << "the tool crashed with signal " << run.signal << "\n" << run.err;
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find(file), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("checked by our reader before assimp"), std::string::npos) << run.err;
  }
}

TEST(bad_mesh_corpus, holds_at_least_forty_meshes_and_scenes_with_the_scene_corpus) {
  EXPECT_GE(generated_cases().size() + std::size(shared_cases), 40u);
}

}  // namespace
}  // namespace pattern::robustness

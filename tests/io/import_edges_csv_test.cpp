// Reading an earlier run's edges.csv back (solve.relax's start_from).
#include "pattern/io/import_edges_csv.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "pattern/error.h"
#include "pattern/io/export_mesh.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "support/run_tool.h"

namespace pattern {
namespace {

using pattern::testing::TempDir;

struct Tube {
  TriangleMesh mesh;
  Topology topo;
};
Tube tube(double edge) {
  Tube t;
  t.mesh = make_cylinder_cut_open(CylinderSpec{.radius = 50.0, .height = 60.0, .edge_length = edge});
  t.topo = build_topology(t.mesh, "tube");
  return t;
}

std::string csv_of(const Tube& t, std::vector<double>& strains) {
  std::vector<double> rest(t.topo.edge_count());
  const std::vector<double> lengths = edge_lengths(t.mesh, t.topo);
  strains.resize(t.topo.edge_count());
  for (int e = 0; e < t.topo.edge_count(); ++e) {
    strains[e] = 0.1 + 1e-3 * e + 1.0 / 3.0 * 1e-5;  // digits that a short format would lose
    rest[e] = lengths[e] / (1.0 + strains[e]);
  }
  return edges_csv(t.mesh, t.topo, rest, strains, std::vector<EdgeKind>(t.topo.edge_count(), EdgeKind::interior));
}

std::filesystem::path write(const TempDir& dir, const std::string& text) {
  const std::filesystem::path file = dir / "edges.csv";
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

TEST(import_edges_csv, strains_read_back_bit_for_bit_from_the_file_io_export_writes) {
  const TempDir dir;
  const Tube t = tube(8.0);
  std::vector<double> strains;
  const auto file = write(dir, csv_of(t, strains));
  const EdgesCsvStrains read = read_edges_csv_strains(file, t.mesh, t.topo);
  EXPECT_TRUE(read.mismatch.empty()) << read.mismatch;
  EXPECT_EQ(read.strains, strains);

  // Written on Windows (CRLF), without its last line end, or with blank lines after: the same.
  std::string crlf;
  for (const char c : csv_of(t, strains)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  std::string unended = csv_of(t, strains);
  unended.pop_back();
  for (const std::string& text : {crlf, unended, csv_of(t, strains) + "\n\n"})
    EXPECT_EQ(read_edges_csv_strains(write(dir, text), t.mesh, t.topo).strains, strains);
}

// Another mesh's file gives no strains, and says why: another edge count, or the same count
// with a vertex moved (the edge's 3D length differs).
TEST(import_edges_csv, another_meshs_file_gives_no_strains_and_says_which_edge_differs) {
  const TempDir dir;
  const Tube coarse = tube(8.0), fine = tube(4.0);
  std::vector<double> strains;
  const auto file = write(dir, csv_of(coarse, strains));
  const EdgesCsvStrains other = read_edges_csv_strains(file, fine.mesh, fine.topo);
  EXPECT_TRUE(other.strains.empty());
  EXPECT_NE(other.mismatch.find("has " + std::to_string(coarse.topo.edge_count()) + " edges, the piece " +
                                std::to_string(fine.topo.edge_count())),
            std::string::npos)
      << other.mismatch;

  Tube moved = coarse;
  moved.mesh.positions[moved.topo.edges[5][1]] += Vec3(0.0, 0.0, 1e-3);
  const EdgesCsvStrains shifted = read_edges_csv_strains(file, moved.mesh, moved.topo);
  EXPECT_TRUE(shifted.strains.empty());
  EXPECT_NE(shifted.mismatch.find(": edge "), std::string::npos) << shifted.mismatch;
  EXPECT_NE(shifted.mismatch.find("mm long"), std::string::npos) << shifted.mismatch;

  // The same lengths in another order: edge 0 of the file is not the piece's edge 0.
  std::string text = csv_of(coarse, strains);
  const size_t first = text.find('\n') + 1, second = text.find('\n', first) + 1, third = text.find('\n', second) + 1;
  text = text.substr(0, first) + text.substr(second, third - second) + text.substr(first, second - first) +
         text.substr(third);
  const EdgesCsvStrains swapped = read_edges_csv_strains(write(dir, text), coarse.mesh, coarse.topo);
  EXPECT_TRUE(swapped.strains.empty());
  EXPECT_NE(swapped.mismatch.find(": edge 0 joins vertices"), std::string::npos) << swapped.mismatch;
}

// The lower half of the tube, its vertices numbered as the tube's: the piece a merge joined
// with more faces keeps its vertex numbers (merge_pieces.h), so the joined mesh's file holds
// every edge of the piece under the same vertex pair, and gives the piece those strains.
TEST(import_edges_csv, a_file_of_the_piece_joined_with_more_faces_gives_its_strains_by_vertex_pair) {
  const TempDir dir;
  const Tube whole = tube(8.0);
  std::vector<double> strains;
  const auto file = write(dir, csv_of(whole, strains));
  Tube half;
  for (const auto& t : whole.mesh.triangles) {
    const double z = (whole.mesh.positions[t[0]].z() + whole.mesh.positions[t[1]].z() + whole.mesh.positions[t[2]].z()) / 3;
    if (z < 30.0) half.mesh.triangles.push_back(t);
  }
  int used = 0;
  for (const auto& t : half.mesh.triangles) used = std::max({used, t[0] + 1, t[1] + 1, t[2] + 1});
  half.mesh.positions.assign(whole.mesh.positions.begin(), whole.mesh.positions.begin() + used);
  half.topo = build_topology(half.mesh, "half");
  ASSERT_LT(half.topo.edge_count(), whole.topo.edge_count());
  const EdgesCsvStrains read = read_edges_csv_strains(file, half.mesh, half.topo);
  ASSERT_TRUE(read.mismatch.empty()) << read.mismatch;
  ASSERT_EQ(read.strains.size(), half.topo.edges.size());
  for (int e = 0; e < half.topo.edge_count(); ++e)
    EXPECT_EQ(read.strains[e], strains[whole.topo.edge_between(half.topo.edges[e][0], half.topo.edges[e][1])]) << e;

  // A vertex of the half moved: that edge's length is not the file's.
  Tube moved = half;
  moved.mesh.positions[moved.topo.edges[3][0]] += Vec3(0.0, 0.0, 1e-3);
  const EdgesCsvStrains other = read_edges_csv_strains(file, moved.mesh, moved.topo);
  EXPECT_TRUE(other.strains.empty());
  EXPECT_NE(other.mismatch.find("and not edge"), std::string::npos) << other.mismatch;
}

// A run that skipped the solver wrote the 3D lengths as rest lengths and every strain 0: no start.
TEST(import_edges_csv, the_file_of_a_run_that_did_not_solve_gives_no_strains) {
  const TempDir dir;
  const Tube t = tube(8.0);
  const std::vector<double> lengths = edge_lengths(t.mesh, t.topo);
  const auto file = write(dir, edges_csv(t.mesh, t.topo, lengths, std::vector<double>(lengths.size(), 0.0),
                                         std::vector<EdgeKind>(t.topo.edge_count(), EdgeKind::interior)));
  const EdgesCsvStrains read = read_edges_csv_strains(file, t.mesh, t.topo);
  EXPECT_TRUE(read.strains.empty());
  EXPECT_NE(read.mismatch.find("did not solve the piece"), std::string::npos) << read.mismatch;
}

// A file that is not an edges.csv is refused, naming the file, the line and what is wrong.
TEST(import_edges_csv, a_malformed_file_is_refused_with_its_line) {
  const TempDir dir;
  const Tube t = tube(8.0);
  std::vector<double> strains;
  const std::string good = csv_of(t, strains);
  const size_t header_end = good.find('\n') + 1;
  const std::string first_row = good.substr(header_end, good.find('\n', header_end) + 1 - header_end);
  const std::string header = "v0,v1,length,rest_length,strain,kind\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "line 1: the file is empty"},
      {"a,b\n", "line 1: the header is 'a,b', not 'v0,v1,length,rest_length,strain,kind'"},
      {header + first_row + "1,2,3,4,5\n", "line 3: 5 columns, not 6"},
      {header + "x,2,3,4,5,sewn\n", "line 2: the vertex ids 'x', '2' are not vertex numbers"},
      {header + "1,99999999999,3,4,5,sewn\n", "line 2: the vertex ids '1', '99999999999' are not vertex numbers"},
      {header + "1,2,3,inf,0.1,sewn\n", "line 2: the rest length 'inf' is not a finite number"},
      {header + "1,2,3,4,nan,sewn\n", "line 2: the strain 'nan' is not a finite number"},
      {header + "1,2,1e999,4,0.1,sewn\n", "line 2: the length '1e999' is not a finite number"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(message);
    const auto file = write(dir, text);
    try {
      read_edges_csv_strains(file, t.mesh, t.topo);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::bad_scene);
      EXPECT_NE(e.message().find(file.string() + ", " + message), std::string::npos) << e.what();
    }
  }
  try {
    read_edges_csv_strains(dir / "missing.csv", t.mesh, t.topo);
    ADD_FAILURE() << "accepted a missing file";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::io_failed);
    EXPECT_NE(e.message().find("missing.csv: no such file"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace pattern

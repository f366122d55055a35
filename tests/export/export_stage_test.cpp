// io.export through its stage, on a garment of two half-cylinders sewn on two seams: the output
// contract (mesh.obj, pattern.obj, edges.csv, pattern.svg), the DXF read back by ezdxf, the SVG
// parsed as XML, and the comparison with a baseline.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "pattern/error.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/io/export_compare.h"
#include "pattern/io/export_mesh.h"
#include "pattern/io/output_dir.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "pattern/mesh/sew.h"
#include "pattern/pipeline/registry.h"
#include "support/garment_fixtures.h"
#include "support/mesh_fixtures.h"
#include "support/run_tool.h"

namespace pattern {
namespace {

using testing::TempDir;

Garment sewn_half_cylinders(bool with_rest_lengths) {
  Garment g = testing::sewn_half_shells();
  if (with_rest_lengths)
    for (auto& p : g.pieces) {
      p.rest_lengths = edge_lengths(p.mesh, p.topology);
      for (double& l : p.rest_lengths) l *= 0.9;  // 10% shorter: every bar stretched by 1/0.9 - 1
      p.strains.assign(p.rest_lengths.size(), 1.0 / 0.9 - 1.0);
    }
  return g;
}

// Runs one built-in stage on `garment` with an empty section, inside `output`.
void run_stage(const std::string& name, Garment& garment, OutputDir& output, RunReport& report, const Scene& scene) {
  const Stage* stage = builtin_registry().find(name);
  ASSERT_NE(stage, nullptr) << name;
  const Options options = Options::parse(stage->info().options, nlohmann::json::object(), name);
  StageRecord record;
  record.name = name;
  StageContext ctx{scene, options, garment, output, report, record, {}};
  stage->run(ctx);
}

std::vector<std::string> lines_of(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Runs /usr/bin/python3 on `script` with `args`; returns the exit status and the output.
std::pair<int, std::string> python(const TempDir& dir, const std::string& script, const std::string& args) {
  const auto file = dir / "check.py";
  std::ofstream(file) << script;
  const std::string command = "/usr/bin/python3 " + file.string() + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  while (pipe && fgets(buffer, sizeof buffer, pipe)) out += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

class ExportStage : public ::testing::Test {
 protected:
  void SetUp() override {
    garment = sewn_half_cylinders(true);
    ASSERT_EQ(garment.seams.size(), 2u);
    output = std::make_unique<OutputDir>(dir / "out");
    scene.baselines = {"lscm"};
    run_stage("flatten.lengths", garment, *output, report, scene);
    run_stage("baseline.lscm", garment, *output, report, scene);
    run_stage("io.export", garment, *output, report, scene);
    output->commit();
    out = dir / "out";
  }
  TempDir dir;
  Garment garment;
  Scene scene;
  RunReport report;
  std::unique_ptr<OutputDir> output;
  std::filesystem::path out;
};

TEST_F(ExportStage, pattern_obj_has_the_mesh_vertices_in_order_the_same_faces_and_z_zero) {
  const auto mesh_lines = lines_of(out / "front/mesh.obj");
  const auto pattern_lines = lines_of(out / "front/pattern.obj");
  const Piece& piece = garment.pieces[0];
  std::vector<std::string> mesh_faces, pattern_faces;
  int vertices = 0;
  for (const auto& l : mesh_lines)
    if (l.rfind("f ", 0) == 0) mesh_faces.push_back(l);
  for (const auto& l : pattern_lines) {
    if (l.rfind("f ", 0) == 0) pattern_faces.push_back(l);
    if (l.rfind("v ", 0) != 0) continue;
    std::istringstream in(l.substr(2));
    double x, y, z;
    in >> x >> y >> z;
    ASSERT_LT(vertices, piece.mesh.vertex_count());
    // 17 significant digits: the numbers read back bit for bit.
    EXPECT_EQ(x, piece.flat_positions[vertices].x());
    EXPECT_EQ(y, piece.flat_positions[vertices].y());
    EXPECT_EQ(z, 0.0);
    ++vertices;
  }
  EXPECT_EQ(vertices, piece.mesh.vertex_count());
  EXPECT_EQ(mesh_faces, pattern_faces);
  EXPECT_EQ(static_cast<int>(mesh_faces.size()), piece.mesh.face_count());
}

TEST_F(ExportStage, edges_csv_lists_every_edge_with_rest_length_strain_and_kind) {
  const auto lines = lines_of(out / "back/edges.csv");
  const Piece& piece = garment.pieces[1];
  ASSERT_EQ(static_cast<int>(lines.size()), piece.topology.edge_count() + 1);
  EXPECT_EQ(lines[0], "v0,v1,length,rest_length,strain,kind");
  int sewn = 0, free = 0;
  for (int e = 0; e < piece.topology.edge_count(); ++e) {
    std::istringstream in(lines[e + 1]);
    std::string field;
    std::vector<std::string> f;
    while (std::getline(in, field, ',')) f.push_back(field);
    ASSERT_EQ(f.size(), 6u);
    EXPECT_EQ(std::stoi(f[0]), piece.topology.edges[e][0]);
    EXPECT_EQ(std::stoi(f[1]), piece.topology.edges[e][1]);
    EXPECT_EQ(std::stod(f[3]), piece.rest_lengths[e]);
    EXPECT_NEAR(std::stod(f[2]) / std::stod(f[3]) - 1.0, std::stod(f[4]), 1e-12);
    sewn += f[5] == "sewn";
    free += f[5] == "free";
  }
  EXPECT_GT(sewn, 0);
  EXPECT_GT(free, 0);
}

TEST_F(ExportStage, svg_parses_and_holds_strain_faces_cut_line_seams_notches_legend_and_name) {
  const std::string script = R"(
import sys, xml.etree.ElementTree as ET
ns = {'s': 'http://www.w3.org/2000/svg'}
root = ET.parse(sys.argv[1]).getroot()
assert root.get('width').endswith('mm'), root.get('width')
groups = {g.get('id'): g for g in root.iter('{http://www.w3.org/2000/svg}g')}
for name in ['strain', 'cut-line', 'seams', 'seam-labels', 'notches', 'legend', 'name']:
    assert name in groups, name
faces = groups['strain'].findall('s:polygon', ns)
assert len(faces) == int(sys.argv[2]), (len(faces), sys.argv[2])
assert len(groups['seams'].findall('s:polyline', ns)) == 2
labels = [t.text for t in groups['seam-labels'].findall('s:text', ns)]
assert all('to back' in l for l in labels), labels
assert len(groups['notches'].findall('s:line', ns)) >= 4
assert any(t.text == 'front' for t in groups['name'].findall('s:text', ns))
print('ok')
)";
  const auto [status, text] =
      python(dir, script, (out / "front/pattern.svg").string() + " " + std::to_string(garment.pieces[0].mesh.face_count()));
  EXPECT_EQ(status, 0) << text;
}

TEST_F(ExportStage, dxf_reads_back_in_ezdxf_with_one_block_per_piece_and_aama_layers) {
  const std::string script = R"(
import sys, ezdxf
doc = ezdxf.readfile(sys.argv[1])
blocks = [b.name for b in doc.blocks if not b.name.startswith('*')]
assert sorted(blocks) == ['back', 'front'], blocks
inserts = [e.dxf.name for e in doc.modelspace() if e.dxftype() == 'INSERT']
assert sorted(inserts) == ['back', 'front'], inserts
for name, n in [('front', int(sys.argv[2])), ('back', int(sys.argv[3]))]:
    b = doc.blocks[name]
    cut = [e for e in b if e.dxftype() == 'POLYLINE' and e.dxf.layer == '1']
    assert len(cut) == 1 and cut[0].is_closed, name
    assert len(list(cut[0].vertices)) == n, (name, len(list(cut[0].vertices)), n)
    assert len([e for e in b if e.dxftype() == 'POLYLINE' and e.dxf.layer == '14']) == 2, name
    assert len([e for e in b if e.dxftype() == 'LINE' and e.dxf.layer == '4']) >= 4, name
    texts = [e.dxf.text for e in b if e.dxftype() == 'TEXT']
    assert 'Piece Name: ' + name in texts, texts
print('ok')
)";
  const auto [status, text] = python(dir, script,
                                     (out / "pattern.dxf").string() + " " +
                                         std::to_string(garment.pieces[0].topology.boundary_loops[0].size()) + " " +
                                         std::to_string(garment.pieces[1].topology.boundary_loops[0].size()));
  EXPECT_EQ(status, 0) << text;
}

TEST_F(ExportStage, comparison_table_and_overlay_put_ours_beside_the_baseline) {
  const std::string md = testing::read_file(out / "compare.md");
  EXPECT_NE(md.find("| ours |"), std::string::npos) << md;
  EXPECT_NE(md.find("| lscm |"), std::string::npos) << md;
  EXPECT_TRUE(std::filesystem::exists(out / "front/overlay.svg"));
  EXPECT_TRUE(std::filesystem::exists(out / "baselines/lscm/front/pattern.obj"));
  const auto& cmp = report.pieces["front"]["compare"];
  // Ours is 10% short everywhere: every bar stretches by 1/0.9 - 1 when worn. LSCM is an isometry.
  EXPECT_NEAR(cmp["ours"]["strain"]["mean"].get<double>(), 1.0 / 0.9 - 1.0, 1e-8);
  EXPECT_NEAR(cmp["lscm"]["strain"]["mean"].get<double>(), 0.0, 1e-8);
  EXPECT_EQ(cmp["ours"]["validity"]["valid"], true);
  // So ours presses Laplace's T / R and the isometry presses nothing, in the table as in the report.
  EXPECT_GT(cmp["ours"]["pressure_map"]["median_pa"].get<double>(), 1.0);
  EXPECT_NEAR(cmp["lscm"]["pressure_map"]["median_pa"].get<double>(), 0.0, 1e-6);
  const auto row = [&](const std::string& method) {
    const size_t at = md.find("| " + method + " |");
    return at == std::string::npos ? std::string() : md.substr(at, md.find('\n', at) - at);
  };
  char ours[64];
  std::snprintf(ours, sizeof ours, "| %.4g (", cmp["ours"]["pressure_map"]["median_pa"].get<double>());
  const size_t pressure_at = row("ours").find(ours);
  EXPECT_NE(pressure_at, std::string::npos) << row("ours") << " lacks " << ours;
  // The friction the patterns need, in the next column.
  ASSERT_TRUE(cmp["ours"].contains("friction_needed") && cmp["ours"]["friction_needed"].contains("median"));
  char friction[64];
  std::snprintf(friction, sizeof friction, "| %.4g (", cmp["ours"]["friction_needed"]["median"].get<double>());
  EXPECT_NE(row("ours").find(friction, pressure_at + 1), std::string::npos) << row("ours") << " lacks " << friction;
}

// The baselines are turned as ours are, the body's up (+z here) up on the sheet: the LSCM
// pattern of a standing half-cylinder is an isometry, so its flat y is the height.
TEST_F(ExportStage, the_lscm_baseline_stands_upright_as_ours_does) {
  const Piece& piece = garment.pieces[0];
  ASSERT_EQ(piece.baselines.size(), 1u);
  const std::vector<Vec2>& lscm = piece.baselines[0].flat_positions;
  ASSERT_EQ(lscm.size(), piece.mesh.positions.size());
  double low = 1e9;
  for (const Vec3& q : piece.mesh.positions) low = std::min(low, q.z());
  for (size_t v = 0; v < lscm.size(); ++v) EXPECT_NEAR(lscm[v].y(), piece.mesh.positions[v].z() - low, 1e-6) << v;
}

TEST_F(ExportStage, seams_keep_equal_flat_lengths_on_both_sides) {
  std::vector<const std::vector<Vec2>*> layouts = {&garment.pieces[0].flat_positions, &garment.pieces[1].flat_positions};
  const auto checks = check_seam_lengths(garment, layouts);
  ASSERT_EQ(checks.size(), 2u);
  for (const auto& c : checks) EXPECT_TRUE(c.equal) << c.seam << " " << c.relative_difference;
}

// compare.md opens with the pressure regions: the mean each asks, each method's mean, median
// and 5 % to 95 % over it; a method with no pressure there gets dashes, not zeros.
TEST(CompareMarkdown, opens_with_the_regions_asked_and_each_methods_mean) {
  PressureMapSummary ours;
  ours.vertices = 10;
  ours.mean = 60.0;
  ours.median = 59.5;
  ours.p05 = 55.25;
  ours.p95 = 64.75;
  PressureMapSummary none;
  const std::string text =
      compare_markdown({}, Material{}, {CompareRegion{"ankle", 70.0, {{"ours", ours}, {"lscm", none}}}});
  const size_t table = text.find("## Pressure regions");
  ASSERT_NE(table, std::string::npos);
  EXPECT_NE(text.find("| ankle | 70 | ours | 60 | 59.5 (55.25 to 64.75) | 0.00% |", table), std::string::npos) << text;
  EXPECT_NE(text.find("| ankle | 70 | lscm | - | - | - |", table), std::string::npos) << text;
  EXPECT_EQ(compare_markdown({}, Material{}).find("Pressure regions"), std::string::npos);
}

// Where the pressure is undefined (eq. 5 on a flat part), pressure.ply says so per vertex: grey,
// 0 Pa and pressure_defined 0, never a nan; a defined vertex is coloured on the ramp, its ends
// at the range's ends, and one outside the range (on an opening) is clamped to them.
TEST(PressurePly, an_undefined_pressure_is_grey_zero_and_flagged_and_the_ramp_is_clamped) {
  const Piece piece = make_piece("disk", make_flat_disk({}));
  std::vector<std::optional<double>> pressures(piece.mesh.vertex_count());
  pressures[1] = 10.0;
  pressures[2] = 30.0;
  pressures[3] = 99.0;
  const std::string text = pressure_ply(piece.mesh, pressures, 10.0, 30.0);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
  }
  std::vector<std::array<int, 4>> seen;  // r, g, b, defined
  std::vector<double> pa;
  for (int v = 0; v < 4 && std::getline(in, line); ++v) {
    std::istringstream row(line);
    double x, y, z, p, mmhg;
    int r, g, b, defined;
    row >> x >> y >> z >> r >> g >> b >> p >> mmhg >> defined;
    seen.push_back({r, g, b, defined});
    pa.push_back(p);
  }
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen[0], (std::array<int, 4>{160, 160, 160, 0}));
  EXPECT_EQ(pa[0], 0.0);
  const Rgb lo = strain_colour(0.0), hi = strain_colour(1.0);
  EXPECT_EQ(seen[1], (std::array<int, 4>{lo.r, lo.g, lo.b, 1}));
  EXPECT_EQ(seen[2], (std::array<int, 4>{hi.r, hi.g, hi.b, 1}));
  EXPECT_EQ(seen[3], (std::array<int, 4>{hi.r, hi.g, hi.b, 1}));
  EXPECT_EQ(pa[3], 99.0);
  EXPECT_THROW(pressure_ply(piece.mesh, {}, 0.0, 1.0), Error);
}

// A piece that flatten.lengths splits (a strip of exactly flat lengths turning 400 degrees,
// overlap_cut.h) is exported as its two parts, like any pieces: their folders, one DXF block
// each, and edges.csv with every part's bars at their rest lengths.
TEST(ExportStageSplit, the_two_parts_of_a_split_piece_are_exported_as_pieces_with_their_seam) {
  const testing::Spiral s = testing::flat_spiral_strip(40);
  Garment garment;
  garment.pieces.push_back(make_piece("strip", s.mesh));
  garment.pieces[0].rest_lengths = s.lengths;
  garment.pieces[0].strains.assign(s.lengths.size(), 0.1);
  TempDir dir;
  OutputDir output(dir / "out");
  RunReport report;
  Scene scene;
  run_stage("flatten.lengths", garment, output, report, scene);
  ASSERT_EQ(garment.pieces.size(), 2u);
  run_stage("io.export", garment, output, report, scene);
  output.commit();
  const auto out = dir / "out";
  for (const Piece& piece : garment.pieces) {
    SCOPED_TRACE(piece.name);
    EXPECT_TRUE(std::filesystem::exists(out / piece.name / "pattern.obj"));
    EXPECT_TRUE(std::filesystem::exists(out / piece.name / "pattern.svg"));
    const auto lines = lines_of(out / piece.name / "edges.csv");
    ASSERT_EQ(lines.size(), static_cast<size_t>(piece.topology.edge_count()) + 1) << "a header and one row per bar";
    // v0,v1,length,rest_length,strain,kind: the part's own rest lengths, bar for bar.
    for (int e = 0; e < piece.topology.edge_count(); ++e) {
      std::istringstream row(lines[static_cast<size_t>(e) + 1]);
      std::string field;
      for (int k = 0; k < 4; ++k) std::getline(row, field, ',');
      EXPECT_EQ(std::stod(field), piece.rest_lengths[e]) << "edge " << e;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(out / "strip")) << "the piece as one is not written";
  const std::string script = R"(
import sys, ezdxf
doc = ezdxf.readfile(sys.argv[1])
blocks = sorted(b.name for b in doc.blocks if not b.name.startswith('*'))
assert blocks == ['strip_1', 'strip_2'], blocks
print('ok')
)";
  const auto [status, text] = python(dir, script, (out / "pattern.dxf").string());
  EXPECT_EQ(status, 0) << text;
  const std::string svg = testing::read_file(out / "strip_1" / "pattern.svg");
  const size_t labels = svg.find("<g id=\"seam-labels\"");
  ASSERT_NE(labels, std::string::npos);
  EXPECT_NE(svg.find(">strip_1+strip_2 to strip_2</text>", labels), std::string::npos) << "the new seam is labelled";
}

TEST(ExportStageGeometric, without_rest_lengths_edges_csv_has_rest_equal_length_and_no_pattern_files) {
  TempDir dir;
  Garment garment = sewn_half_cylinders(false);
  Scene scene;
  RunReport report;
  OutputDir output(dir / "out");
  run_stage("io.export", garment, output, report, scene);
  output.commit();
  const auto lines = lines_of(dir / "out/front/edges.csv");
  ASSERT_GT(lines.size(), 1u);
  for (size_t i = 1; i < lines.size(); ++i) {
    std::istringstream in(lines[i]);
    std::vector<std::string> f;
    for (std::string field; std::getline(in, field, ',');) f.push_back(field);
    ASSERT_EQ(f.size(), 6u);
    EXPECT_EQ(f[2], f[3]);
    EXPECT_EQ(f[4], "0");
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "out/front/mesh.obj"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out/front/pattern.obj"));
  EXPECT_EQ(report.pieces["front"]["export"]["geometric"], true);
}

}  // namespace
}  // namespace pattern

namespace pattern {
namespace {

TEST_F(ExportStage, uv_obj_maps_the_pattern_into_the_unit_square_and_back_to_mm) {
  const auto lines = lines_of(out / "front/pattern_uv.obj");
  const Piece& piece = garment.pieces[0];
  std::vector<Vec2> uv;
  int v = 0, f = 0;
  for (const auto& l : lines) {
    if (l.rfind("vt ", 0) == 0) {
      std::istringstream in(l.substr(3));
      double a, b;
      in >> a >> b;
      uv.emplace_back(a, b);
    } else if (l.rfind("v ", 0) == 0) {
      ++v;
    } else if (l.rfind("f ", 0) == 0) {
      ++f;
      EXPECT_NE(l.find('/'), std::string::npos) << l;
    }
  }
  ASSERT_EQ(static_cast<int>(uv.size()), piece.mesh.vertex_count());
  EXPECT_EQ(v, piece.mesh.vertex_count());
  EXPECT_EQ(f, piece.mesh.face_count());
  double lo = 1, hi = 0;
  for (const auto& t : uv) {
    lo = std::min({lo, t.x(), t.y()});
    hi = std::max({hi, t.x(), t.y()});
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_NEAR(hi, 1.0, 1e-12);  // the larger side spans [0, 1]
  // Distances in uv are the pattern's distances over one common scale.
  const double s = (piece.flat_positions[1] - piece.flat_positions[0]).norm() / (uv[1] - uv[0]).norm();
  for (int k = 2; k < 20; ++k)
    EXPECT_NEAR((piece.flat_positions[k] - piece.flat_positions[0]).norm(), s * (uv[k] - uv[0]).norm(), 1e-9 * s);
}

TEST_F(ExportStage, strain_ply_has_a_coloured_vertex_per_mesh_vertex_with_its_mean_bar_strain) {
  const auto lines = lines_of(out / "front/strain.ply");
  const Piece& piece = garment.pieces[0];
  ASSERT_GT(lines.size(), 12u);
  EXPECT_EQ(lines[0], "ply");
  EXPECT_EQ(lines[1], "format ascii 1.0");
  size_t header_end = 0;
  while (header_end < lines.size() && lines[header_end] != "end_header") ++header_end;
  ASSERT_LT(header_end, lines.size());
  bool has_vertex_count = false, has_strain = false;
  for (size_t i = 0; i < header_end; ++i) {
    has_vertex_count |= lines[i] == "element vertex " + std::to_string(piece.mesh.vertex_count());
    has_strain |= lines[i] == "property double strain";
  }
  EXPECT_TRUE(has_vertex_count);
  EXPECT_TRUE(has_strain);
  ASSERT_EQ(lines.size(), header_end + 1 + piece.mesh.vertex_count() + piece.mesh.face_count());
  // Every bar has strain 1/0.9 - 1, so every vertex has that mean strain.
  for (int v = 0; v < piece.mesh.vertex_count(); ++v) {
    std::istringstream in(lines[header_end + 1 + v]);
    double x, y, z, strain;
    int r, g, b;
    in >> x >> y >> z >> r >> g >> b >> strain;
    EXPECT_EQ(x, piece.mesh.positions[v].x());
    EXPECT_NEAR(strain, 1.0 / 0.9 - 1.0, 1e-12);
    EXPECT_TRUE(r >= 0 && r <= 255 && g >= 0 && g <= 255 && b >= 0 && b <= 255);
  }
}

// Every bar is stretched alike, so the body feels Laplace's law T / R everywhere off the cuffs
// (T = k * strain): pressure.ply gives it per vertex in Pa and mmHg, flagged defined, and the
// report's pressure map summarises the same figure.
TEST_F(ExportStage, pressure_ply_gives_laplaces_law_per_vertex_in_pa_and_mmhg) {
  const auto lines = lines_of(out / "front/pressure.ply");
  const Piece& piece = garment.pieces[0];
  size_t header_end = 0;
  while (header_end < lines.size() && lines[header_end] != "end_header") ++header_end;
  ASSERT_LT(header_end, lines.size());
  std::vector<std::string> properties;
  for (size_t i = 0; i < header_end; ++i)
    if (lines[i].rfind("property ", 0) == 0 && lines[i].find("list") == std::string::npos)
      properties.push_back(lines[i]);
  const std::vector<std::string> expected = {"property double x",           "property double y",
                                             "property double z",           "property uchar red",
                                             "property uchar green",        "property uchar blue",
                                             "property double pressure_pa", "property double pressure_mmhg",
                                             "property uchar pressure_defined"};
  EXPECT_EQ(properties, expected);
  ASSERT_EQ(lines.size(), header_end + 1 + piece.mesh.vertex_count() + piece.mesh.face_count());
  double radius = 0;
  for (const Vec3& q : piece.mesh.positions) radius = std::max(radius, std::hypot(q.x(), q.y()));
  const double laplace = 1000.0 * garment.material.stiffness * (1.0 / 0.9 - 1.0) / radius;
  std::vector<std::uint8_t> on_opening(piece.mesh.vertex_count(), 0);
  for (int e = 0; e < piece.topology.edge_count(); ++e)
    if (piece.edge_kind[e] == EdgeKind::free)
      on_opening[piece.topology.edges[e][0]] = on_opening[piece.topology.edges[e][1]] = 1;
  int inside = 0;
  for (int v = 0; v < piece.mesh.vertex_count(); ++v) {
    std::istringstream in(lines[header_end + 1 + v]);
    double x, y, z, pa, mmhg;
    int r, g, b, defined;
    in >> x >> y >> z >> r >> g >> b >> pa >> mmhg >> defined;
    ASSERT_FALSE(in.fail()) << lines[header_end + 1 + v];
    EXPECT_EQ(x, piece.mesh.positions[v].x());
    EXPECT_EQ(defined, 1) << v;
    EXPECT_TRUE(std::isfinite(pa) && std::isfinite(mmhg));
    EXPECT_NEAR(mmhg * 133.322, pa, 1e-12 * std::abs(pa) + 1e-15);
    EXPECT_TRUE(r >= 0 && r <= 255 && g >= 0 && g <= 255 && b >= 0 && b <= 255);
    if (on_opening[v]) continue;
    ++inside;
    EXPECT_NEAR(pa, laplace, 1e-9 * laplace) << v;
  }
  const auto& map = report.pieces["front"]["pattern"]["pressure_map"];
  EXPECT_EQ(map["vertices"], inside);
  EXPECT_EQ(map["undefined"], 0);
  EXPECT_NEAR(map["mean_pa"].get<double>(), laplace, 1e-9 * laplace);
  EXPECT_NEAR(map["mean_mmhg"].get<double>(), laplace / 133.322, 1e-9 * laplace);
}

}  // namespace
}  // namespace pattern

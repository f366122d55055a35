// Measurements for docs/solver.md (the paper's own cylinder result, real meshes from
// ../shared/meshes in both modes). They take minutes, so they run only when
// PATTERN_SOLVER_REPORT names a folder; each writes a JSON file there and prints a table.
// (They belong in benchmarks/quality once that folder has a target for them.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "pattern/error.h"
#include "pattern/io/import_mesh.h"
#include <map>
#include "pattern/mesh/geometry.h"
#include "pattern/solve/pressure.h"
#include "pattern/solve/relax.h"
#include "solve/solve_fixtures.h"
#include "support/shared_meshes.h"

namespace pattern {
namespace {

using pattern::testing::make_garment;

std::string report_dir() {
  const char* d = std::getenv("PATTERN_SOLVER_REPORT");
  return d ? d : "";
}

#define REPORT_OR_SKIP()                                                                      \
  const std::string dir = report_dir();                                                       \
  if (dir.empty()) GTEST_SKIP() << "measurement; set PATTERN_SOLVER_REPORT=<folder> to run it"

// Mean over the rings of the pattern's circumference (relaxed hoop lengths of a ring, over both
// half-shells), and the ring at the anchor.
std::pair<double, double> pattern_lengths(const Garment& g, const RelaxResult& r) {
  std::map<long, double> rings;
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    const Piece& piece = g.pieces[p];
    for (int e = 0; e < piece.topology.edge_count(); ++e) {
      const Vec3& a = piece.mesh.positions[piece.topology.edges[e][0]];
      const Vec3& b = piece.mesh.positions[piece.topology.edges[e][1]];
      if (std::abs(a.z() - b.z()) < 1e-9) rings[std::lround(a.z() * 1000)] += r.pieces[p].rest_lengths[e];
    }
  }
  double mean = 0;
  for (const auto& [z, c] : rings) mean += c / rings.size();
  const double za = g.pieces[0].mesh.positions[g.pieces[0].anchors[0].vertex].z();
  return {mean, rings[std::lround(za * 1000)]};
}

TEST(solver_measurements, paper_mode_cylinder_pattern_lengths_against_the_paper) {
  REPORT_OR_SKIP();
  nlohmann::json out = nlohmann::json::array();
  std::cout << "mode     R_mm   edge_mm  iters  conv  mean_C0_mm  anchor_C0_mm  strain(2piR/C0-1)  seconds\n";
  for (double radius : {54.75, 64.75})
    for (double edge : {8.0, 4.0, 2.0})
      for (RelaxMode mode : {RelaxMode::paper, RelaxMode::standard}) {
        Garment g = pattern::testing::half_shell_cylinder(radius, edge, 50.0);
        g.material.s = 242.56;
        RelaxOptions o;
        o.mode = mode;
        const RelaxResult r = relax_lengths(g, o);
        const auto [mean, anchor] = pattern_lengths(g, r);
        const double strain = 2 * std::numbers::pi * radius / anchor - 1;
        char line[256];
        std::snprintf(line, sizeof line, "%-7s %6.2f %8.1f %6d %5d %11.2f %13.2f %18.4f %8.2f\n",
                      std::string(to_string(mode)).c_str(), radius, edge, r.iterations, int(r.converged), mean, anchor,
                      strain, r.seconds);
        std::cout << line << std::flush;
        out.push_back({{"mode", to_string(mode)}, {"radius", radius}, {"edge", edge}, {"iterations", r.iterations},
                       {"converged", r.converged}, {"mean_circumference", mean}, {"anchor_circumference", anchor},
                       {"strain", strain}, {"seconds", r.seconds},
                       {"paper_length", radius < 60 ? 269.32 : 305.33}});
      }
  std::ofstream(dir + "/paper_cylinders.json") << out.dump(2) << "\n";
}

// Anchor vertices spread along the mesh's longest axis, on its surface, at fractions of the
// extent; the target is the model's pressure of a uniform strain there, so that it is feasible.
void add_anchors(Garment& g, int count, PressureModel model) {
  Piece& piece = g.pieces[0];
  const Box3 box = bounding_box(piece.mesh);
  const Vec3 ext = box.max - box.min;
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (ext[k] > ext[axis]) axis = k;
  const std::vector<double> fractions = count == 1   ? std::vector<double>{0.5}
                                        : count == 3 ? std::vector<double>{0.3, 0.5, 0.7}
                                                     : std::vector<double>{0.25, 0.4, 0.55, 0.7};
  const std::vector<double> strains = {0.10, 0.15, 0.08, 0.12};
  const PressureGeometry geo = pressure_geometry(piece.mesh, piece.topology);
  for (int i = 0; i < count; ++i) {
    const double level = box.min[axis] + fractions[i] * ext[axis];
    int best = -1;
    double best_d = 1e300;
    for (int v = 0; v < piece.mesh.vertex_count(); ++v) {
      if (piece.topology.is_boundary_vertex[v] || piece.topology.vertex_edges.size(v) == 0) continue;
      const Vec3& p = piece.mesh.positions[v];
      const int other = (axis + 1) % 3;
      const double d = std::abs(p[axis] - level) * 10 - p[other];  // on the +other side
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    }
    const std::vector<double> uniform(piece.topology.edge_count(), strains[i]);
    double target = 0;
    if (model == PressureModel::membrane) {
      target = membrane_pressures(piece.mesh, piece.topology, uniform, g.material.stiffness)[best];
    } else {
      const auto pp = paper_pressures(piece.mesh, piece.topology, uniform, g.material.s);
      target = pp[best].value_or(0.0);
    }
    Anchor a;
    a.vertex = best;
    a.point = piece.mesh.positions[best];
    a.value = target;
    piece.anchors.push_back(a);
  }
}

void run_real_mesh(const std::string& name, const std::filesystem::path& file, double scale, nlohmann::json& out) {
  ImportOptions io;
  io.scale = scale;
  const ImportResult imported = import_mesh(file, io);
  // PATTERN_MEASURE_MODE=paper|default runs one mode only; PATTERN_MEASURE_MAX_IT caps the
  // iterations (the leg's 500 paper-mode iterations take 6 to 10 minutes per run).
  const char* only_mode = std::getenv("PATTERN_MEASURE_MODE");
  const char* max_it = std::getenv("PATTERN_MEASURE_MAX_IT");
  for (RelaxMode mode : {RelaxMode::paper, RelaxMode::standard})
    for (int anchors : {0, 1, 3, 4}) {
      if (only_mode && to_string(mode) != std::string_view(only_mode)) continue;
      Garment g = make_garment({imported.mesh}, false);
      g.pieces[0].name = name;
      if (mode == RelaxMode::paper) g.material.s = 1.0;  // as in the paper's Table 1
      add_anchors(g, anchors, mode == RelaxMode::paper ? PressureModel::paper : PressureModel::membrane);
      RelaxOptions o;
      o.mode = mode;
      if (max_it) o.max_iterations = std::max(1, std::atoi(max_it));
      RelaxResult r;
      std::string error;
      try {
        r = relax_lengths(g, o);
      } catch (const Error& e) {
        error = e.message();
      }
      const RelaxMetrics m = r.pieces.empty() ? RelaxMetrics{} : r.pieces[0].metrics;
      char line[320];
      std::snprintf(line, sizeof line, "%-8s %-7s %2d  it %4d conv %d  E_P %9.2e  E_P_rel %9.2e  E_F %9.2e  Eth_mean %9.2e  Eth_max %9.2e  eps [%8.2e, %8.2e]  zero %5d  %7.1fs %s\n",
                    name.c_str(), std::string(to_string(mode)).c_str(), anchors, r.iterations, int(r.converged),
                    m.E_P.value_or(0), m.E_P_relative.value_or(0), m.E_F, m.E_theta_mean, m.E_theta_max, m.strain_min,
                    m.strain_max, m.bars_at_zero, r.seconds, error.c_str());
      std::cout << line << std::flush;
      out.push_back({{"mesh", name}, {"mode", to_string(mode)}, {"anchors", anchors}, {"iterations", r.iterations},
                     {"converged", r.converged}, {"E_P", m.E_P ? nlohmann::json(*m.E_P) : nlohmann::json()},
                     {"E_P_relative", m.E_P_relative ? nlohmann::json(*m.E_P_relative) : nlohmann::json()},
                     {"E_F", m.E_F}, {"E_theta_mean", m.E_theta_mean}, {"E_theta_max", m.E_theta_max},
                     {"strain_min", m.strain_min}, {"strain_max", m.strain_max}, {"bars_at_zero", m.bars_at_zero},
                     {"vertices", imported.mesh.vertex_count()}, {"seconds", r.seconds}, {"error", error}});
    }
}

TEST(solver_measurements, real_meshes_free_and_with_1_3_4_anchors_in_both_modes) {
  REPORT_OR_SKIP();
  PATTERN_SHARED_MESH_OR_SKIP(socks, "mpfb2/better_socks_low.obj");
  PATTERN_SHARED_MESH_OR_SKIP(leg, "openlimb/Mean_Skin_Shape.stl");
  nlohmann::json out = nlohmann::json::array();
  // PATTERN_MEASURE_MESHES=socks or =leg runs one mesh only.
  const char* only_mesh = std::getenv("PATTERN_MEASURE_MESHES");
  auto wanted = [&](const char* name) { return !only_mesh || std::string_view(only_mesh) == name; };
  if (wanted("socks")) run_real_mesh("socks", socks, 100.0, out);  // MakeHuman meshes are in dm
  std::ofstream(dir + "/real_meshes.json") << out.dump(2) << "\n";
  const char* leg_scale = std::getenv("PATTERN_LEG_SCALE");
  // The OpenLimb shape is dimensionless, 0.67 units long: read as metres it is leg-sized.
  if (wanted("leg")) run_real_mesh("leg", leg, leg_scale ? std::atof(leg_scale) : 1000.0, out);
  std::ofstream(dir + "/real_meshes.json") << out.dump(2) << "\n";
}

}  // namespace
}  // namespace pattern

// The solver's acceptance figures (issue 6, acceptance 2 and 4), in two sections, and a third
// on the same meshes:
//
//  paper_result  half-shell cylinders (the solver tests' half_shell_cylinder, height 100 mm, two
//                seams, one 50 Pa anchor at mid-height) with R = 54.75 and 64.75 mm and edges of
//                8, 4, 2 mm, in paper mode (s = 242.56) and in default mode: the pattern length
//                C0 of the anchor ring against the paper's 269.32 and 305.33 mm.
//  real_meshes   the OpenLimb leg as it is (one piece, free rim) and cut into a front and a back
//                half (meshes/scenes/liner.json), MakeHuman's socks as
//                meshes/scenes/socks.json cuts them, and two sleeves cut from bodies
//                (forearm_two_piece.json, knee_sleeve.json), each free and with 1, 3 and 4
//                anchors (like the paper's Fig. 6), in both modes: Table 1's errors in paper mode,
//                E_theta_max <= 1e-9 with every eps >= 0 in default mode.
//  warm_start    (not in the default run) the real meshes with the --anchors counts above 0,
//                default mode: solved, then with every pressure --warm-change times as high,
//                once afresh and once from the first solve's strains (RelaxStart::piece_strains,
//                solve.relax's start_from; docs/solver.md item 23), all three in one child.
//
// Every solve runs in a forked child with a CPU-time limit and an iteration cap, so that one
// slow case costs only its own row; the JSON is rewritten after every solve, so a killed run
// keeps what it measured. A short table per section is printed last. docs/performance.md explains the
// fields.
//
// Usage: bench_acceptance [--help] [--sections paper_result,real_meshes,warm_start] [--radii 54.75,64.75]
//                         [--edges 8,4,2] [--meshes leg,liner,socks,forearm_two_piece,knee_sleeve]
//                         [--modes paper,default] [--anchors 0,1,3,4] [--max-iterations 500]
//                         [--time-limit 30] [--paper-time-limit 120] [--leg-faces 0]
//                         [--leg-scale 1000] [--anchor-strain-scale 1] [--initial-strain S]
//                         [--warm-change 1.1] [--out acceptance.json] [--shared DIR]
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_args.h"
#include "bench_child.h"
#include "bench_clock.h"
#include "bench_scene.h"
#include "bench_text.h"
#include "pattern/error.h"
#include "pattern/garment.h"
#include "pattern/io/import_mesh.h"
#include "pattern/io/output_dir.h"
#include "pattern/io/scene.h"
#include "pattern/mesh/geometry.h"
#include "pattern/pipeline/pipeline.h"
#include "pattern/pipeline/registry.h"
#include "pattern/report.h"
#include "pattern/solve/axis_anchors.h"
#include "pattern/solve/pressure.h"
#include "pattern/solve/relax.h"
#include "solve/solve_fixtures.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace pattern;

namespace {

using bench::cpu_now;
using bench::in_child;
using bench::now_seconds;
using bench::fmt;
using bench::number;
using bench::remesh_to;

struct Args {
  std::vector<std::string> sections{"paper_result", "real_meshes"};
  std::vector<double> radii{54.75, 64.75};
  std::vector<double> edges{8.0, 4.0, 2.0};
  std::vector<std::string> meshes{"leg", "liner", "socks", "forearm_two_piece", "knee_sleeve"};
  std::vector<std::string> modes{"paper", "default"};
  std::vector<int> anchors{0, 1, 3, 4};
  // Per solve, both sections: the caps that keep the default run under about 15 minutes of CPU
  // time. 500 iterations is the solver's own default; paper mode's iterations are cheap (500 in
  // 11-13 s on the 4.5k-face real meshes), default mode's are not (the 4.8k-face leg did not
  // finish in 60 s), so the CPU limit is what stops default mode. A capped row says so
  // (`converged` false; `error` on a run stopped at the time limit).
  int max_iterations = 500;
  int time_limit = 30;        // seconds per real-mesh solve: default mode's max_seconds (wall), 3x + 60 of CPU for the child
  int paper_time_limit = 120;  // CPU seconds per cylinder solve (paper mode at 2 mm: 57-69 s)
  // The OpenLimb leg remeshed to about this many faces; 0: as in the file (19 161 faces), which
  // issue 6 asks for ("the leg as it is"). The angle defects a solve leaves scale with the face
  // size, so the two do not give the same E_theta.
  int leg_faces = 0;
  double leg_scale = 1000.0;  // mm per unit: the shape is dimensionless, 0.67 units long; as metres it is leg-sized
  double anchor_strain_scale = 1.0;     // the anchors ask the pressures of this times their uniform strains
  std::optional<double> initial_strain;  // paper mode's start (RelaxOptions::initial_strain); unset: its own
  double warm_change = 1.1;              // warm_start: the factor on every pressure anchor's target
  fs::path out = "acceptance.json";
  fs::path shared = PATTERN_SHARED_MESHES;
  fs::path scenes = PATTERN_SOURCE_DIR "/meshes/scenes";
};

bool wanted(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

RelaxMode mode_of(const std::string& name) {
  if (name == "paper") return RelaxMode::paper;
  if (name == "default") return RelaxMode::standard;
  throw Error(ErrorCode::bad_usage, "--modes " + name + ": no such mode", "use paper, default or both");
}

// ---------------------------------------------------------------------------------------------
// paper_result

constexpr double paper_s = 242.56, paper_pressure = 50.0;

double paper_length(double radius) { return radius < 60 ? 269.32 : 305.33; }

// The pattern's circumference: the relaxed hoop lengths of one ring (bars at constant z) over
// both half-shells. Returns {mean over the rings, the ring of the anchor}.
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
  for (const auto& [z, c] : rings) mean += c / static_cast<double>(rings.size());
  const double za = g.pieces[0].mesh.positions[g.pieces[0].anchors[0].vertex].z();
  const auto at = rings.find(std::lround(za * 1000));
  return {mean, at == rings.end() ? 0.0 : at->second};
}

json paper_case(double radius, double edge, const std::string& mode_name, const Args& args) {
  json row = in_child(
      [&] {
        const RelaxMode mode = mode_of(mode_name);
        Garment g = testing::half_shell_cylinder(radius, edge, paper_pressure);
        g.material.s = paper_s;
        int faces = 0, bars = 0;
        for (const Piece& p : g.pieces) faces += p.mesh.face_count(), bars += p.topology.edge_count();
        RelaxOptions o;
        o.mode = mode;
        o.max_iterations = args.max_iterations;
        const double cpu_start = cpu_now();
        const RelaxResult r = relax_lengths(g, o);
        const auto [mean, anchor] = pattern_lengths(g, r);
        json row = {{"faces", faces}, {"bars", bars}, {"iterations", r.iterations}, {"converged", r.converged},
                    {"stalled", r.stalled}, {"final_delta_norm2", number(r.final_delta_norm2)},
                    {"anchor_circumference", number(anchor)}, {"mean_circumference", number(mean)},
                    {"strain", number(2 * std::numbers::pi * radius / anchor - 1)},
                    {"difference_to_paper", number(anchor / paper_length(radius) - 1)},
                    {"solve_seconds", r.seconds}, {"solve_cpu_seconds", cpu_now() - cpu_start},
                    {"backend", r.backend}};
        return row;
      },
      args.paper_time_limit);
  // Also on rows whose child was stopped.
  row["mode"] = mode_name;
  row["radius"] = radius;
  row["edge"] = edge;
  row["s"] = paper_s;
  row["pressure"] = paper_pressure;
  row["paper_length"] = paper_length(radius);
  return row;
}

// ---------------------------------------------------------------------------------------------
// real_meshes

// A garment ready for its anchors: pieces, seams and edge kinds.
struct RealCase {
  std::string name;
  std::string source;
  Garment garment;
  std::string skipped;  // why the case cannot run (a missing mesh); empty when it can
  double prepare_seconds = 0;
};

RealCase prepare_leg(const Args& args) {
  RealCase c;
  c.name = "leg";
  const fs::path file = args.shared / "openlimb" / "Mean_Skin_Shape.stl";
  if (!fs::exists(file)) {
    c.skipped = file.string() + " is missing (the shared meshes, ../shared/meshes/SOURCES.md); the leg was not run";
    return c;
  }
  const double start = now_seconds();
  ImportOptions io;
  io.scale = args.leg_scale;
  TriangleMesh mesh = import_mesh(file, io).mesh;
  std::ostringstream source;
  source << "openlimb/Mean_Skin_Shape.stl x " << args.leg_scale << " mm, one piece, free rim, "
         << (args.leg_faces > 0 ? "remeshed to about " + std::to_string(args.leg_faces) + " faces" : "as in the file");
  if (args.leg_faces > 0) mesh = remesh_to(mesh, args.leg_faces, "leg");
  c.garment.pieces.push_back(make_piece("leg", std::move(mesh), "openlimb/Mean_Skin_Shape.stl"));
  c.source = source.str();
  c.prepare_seconds = now_seconds() - start;
  return c;
}

// The scene's pieces after the stages up to seams.tag, as `pattern run --only seams.tag` would
// leave them: the garment exactly as solve.relax would get it, without the scene's own anchors.
RealCase prepare_scene(const std::string& name, const Args& args) {
  RealCase c;
  c.name = name;
  // Stages may stage files; the folder is never committed, so nothing is left behind.
  bench::SceneGarment s = bench::scene_garment(args.scenes / (name + ".json"),
                                               fs::absolute(args.out).parent_path() / ("acceptance_scene_" + name), {"seams.tag"});
  c.skipped = s.skipped;
  if (!c.skipped.empty()) return c;
  c.garment = std::move(s.garment);
  for (Piece& piece : c.garment.pieces) piece.anchors.clear();  // ours replace the scene's
  c.source = s.source;
  c.prepare_seconds = s.seconds;
  return c;
}

// `count` pressure anchors by axis_anchors (pattern/solve/axis_anchors.h), under the mode's
// pressure model, so that the targets are about feasible and both modes get the same
// vertices. Returns what was placed.
json add_anchors(Garment& g, int count, RelaxMode mode, double strain_scale) {
  const PressureModel model = mode == RelaxMode::paper ? PressureModel::paper : g.material.pressure_model;
  const AxisAnchors placed = add_axis_anchors(g, count, model, strain_scale);
  json list = json::array();
  for (const AxisAnchor& a : placed.anchors)
    list.push_back({{"piece", g.pieces[placed.piece].name}, {"vertex", a.vertex}, {"point", {a.point.x(), a.point.y(), a.point.z()}},
                    {"pressure", a.pressure}, {"uniform_strain", a.uniform_strain}});
  return list;
}

// The garment's figures from the per-piece ones: E_theta_max, strain min and max over pieces;
// E_theta_mean weighted by interior vertices, strain mean by bars; bars at zero summed; E_F the
// garment's own (each sewn node once; the pieces' sum counts it once per piece) and
// E_F_relative the largest piece's (relax.h); E_P = mean |p - p0| over all pressure anchors
// (eq. 21), E_P_relative = E_P / mean |p0|, as relax_lengths does per piece.
json garment_metrics(const RelaxResult& r) {
  double theta_max = 0, theta_sum = 0, strain_sum = 0, e_f_relative = 0, ep_sum = 0, p0_sum = 0;
  double strain_min = 1e300, strain_max = -1e300;
  int interior = 0, bars = 0, at_zero = 0, ep_count = 0;
  for (const PieceRelaxResult& p : r.pieces) {
    const RelaxMetrics& m = p.metrics;
    theta_max = std::max(theta_max, m.E_theta_max);
    theta_sum += m.E_theta_mean * m.interior_vertices;
    interior += m.interior_vertices;
    strain_sum += m.strain_mean * m.bars;
    bars += m.bars;
    strain_min = std::min(strain_min, m.strain_min);
    strain_max = std::max(strain_max, m.strain_max);
    e_f_relative = std::max(e_f_relative, m.E_F_relative);
    at_zero += m.bars_at_zero;
    for (const AnchorResult& a : p.anchors)
      if (a.target == AnchorTarget::pressure && a.achieved) {
        ep_sum += std::abs(*a.achieved - a.value);
        p0_sum += std::abs(a.value);
        ++ep_count;
      }
  }
  json m = {{"E_theta_max", number(theta_max)}, {"E_theta_mean", number(interior ? theta_sum / interior : 0.0)},
            {"E_F", number(r.E_F)}, {"E_F_relative", number(e_f_relative)}, {"strain_min", number(bars ? strain_min : 0.0)},
            {"strain_mean", number(bars ? strain_sum / bars : 0.0)}, {"strain_max", number(bars ? strain_max : 0.0)},
            {"bars_at_zero", at_zero}, {"bars", bars}, {"interior_vertices", interior},
            {"equilibrium_nodes", r.equilibrium_nodes},
            {"E_F_per_node", number(r.equilibrium_nodes ? r.E_F / r.equilibrium_nodes : 0.0)}};
  if (ep_count) {
    m["E_P"] = number(ep_sum / ep_count);
    if (p0_sum > 0) m["E_P_relative"] = number(ep_sum / p0_sum);
  }
  return m;
}

// Table 1 of the paper (paper mode) or the default mode's own criterion; `failed` lists what
// missed, with the figure. `e_f` is the key Table 1's E_F is read as: "E_F", eq. 22's sum over
// nodes (the reading so far), or "E_F_per_node", its mean (docs/solver.md, "Eq. 22 read as a mean").
json criterion(const std::string& mode, const json& m, const char* e_f = "E_F") {
  json failed = json::array();
  auto check = [&](const char* key, double limit, bool at_most) {
    if (!m.contains(key)) return;
    if (!m[key].is_number()) {
      failed.push_back(std::string(key) + " is not finite");
      return;
    }
    const double v = m[key].get<double>();
    if (at_most ? v <= limit : v >= limit) return;
    char text[96];
    std::snprintf(text, sizeof text, "%s %.3g %s %.3g", key, v, at_most ? ">" : "<", limit);
    failed.push_back(text);
  };
  if (mode == "paper") {
    check("E_theta_max", 0.038, true);
    check("E_theta_mean", 2.8e-3, true);
    check(e_f, 3.2e-3, true);
    check("E_P", 1.6e-4, true);  // only with pressure anchors
    return {{"name", std::string("Table 1: E_theta_max <= 0.038, E_theta_mean <= 2.8e-3, ") + e_f +
                         " <= 3.2e-3, E_P <= 1.6e-4"},
            {"met", failed.empty()}, {"failed", failed}};
  }
  check("E_theta_max", 1e-9, true);
  check("strain_min", 0.0, false);
  return {{"name", "E_theta_max <= 1e-9, every eps >= 0"}, {"met", failed.empty()}, {"failed", failed}};
}

json real_case(const Garment& g, const std::string& mode_name, const Args& args) {
  return in_child(
      [&] {
        RelaxOptions o;
        o.mode = mode_of(mode_name);
        o.max_iterations = args.max_iterations;
        // Default mode: the solver's own time limit (wall time), so a slow solve still returns
        // what it has; the child's CPU cap below is only the backstop. Paper mode keeps its 500
        // iterations (11 to 14 s on the 4.5k-face meshes, 78 to 87 s on the leg as in the file),
        // so its cap does not follow --time-limit.
        if (o.mode == RelaxMode::standard) o.max_seconds = args.time_limit;
        if (o.mode == RelaxMode::paper) o.initial_strain = args.initial_strain;
        const double cpu_start = cpu_now();
        const RelaxResult r = relax_lengths(g, o);
        json row = {{"iterations", r.iterations}, {"converged", r.converged}, {"stalled", r.stalled},
                    {"time_limited", r.time_limited}, {"projected_flat", r.projected_flat}, {"restored_flat", r.restored_flat},
                    {"interior_point_from", r.interior_point_from}, {"final_delta_norm2", number(r.final_delta_norm2)},
                    {"final_residual_norm2", number(r.final_residual_norm2)}, {"solve_seconds", r.seconds},
                    {"solve_cpu_seconds", cpu_now() - cpu_start}, {"backend", r.backend}};
        // How hard the steps were: solves of bound pivoting per iteration, the steps a blocking
        // inequality row cut short, the steps the line search cut, the steps whose accepted
        // point needed second-order corrections, the damping raises of refused
        // factorisations, and the cuts of the flatness rows' negative curvature and the steps
        // taken with some of it cut (docs/solver.md items 5, 10, 15 and 18).
        int qp_max = 0, qp_total = 0, blocked = 0, cut = 0, corrected = 0, raises = 0, joined = 0, curvature_cuts = 0,
            curvature_cut_steps = 0;
        for (const RelaxIteration& h : r.history) {
          qp_max = std::max(qp_max, h.qp_solves);
          qp_total += h.qp_solves;
          blocked += h.blocked;
          cut += h.step_length > 0 && h.step_length < 1;
          corrected += h.corrections > 0;
          raises += h.damping_raises;
          joined += h.rows_joined;
          curvature_cuts += h.curvature_cuts;
          curvature_cut_steps += h.curvature_kept < 1;
        }
        row["qp_solves_max"] = qp_max;
        row["qp_solves_total"] = qp_total;
        row["blocked_steps"] = blocked;
        row["cut_steps"] = cut;
        row["corrected_steps"] = corrected;
        row["damping_raises"] = raises;
        row["rows_joined"] = joined;
        row["curvature_cuts"] = curvature_cuts;
        row["steps_with_curvature_cut"] = curvature_cut_steps;
        if (!r.history.empty() && r.history.back().stationarity >= 0)
          row["final_stationarity"] = number(r.history.back().stationarity);
        row["metrics"] = garment_metrics(r);
        row["criterion"] = criterion(mode_name, row["metrics"]);
        if (mode_name == "paper") row["criterion_per_node"] = criterion(mode_name, row["metrics"], "E_F_per_node");
        json pieces = json::object();
        for (const PieceRelaxResult& p : r.pieces) {
          const RelaxMetrics& m = p.metrics;
          json pm = {{"E_theta_max", number(m.E_theta_max)}, {"E_theta_mean", number(m.E_theta_mean)}, {"E_F", number(m.E_F)},
                     {"E_F_relative", number(m.E_F_relative)},
                     {"strain_min", number(m.strain_min)}, {"strain_mean", number(m.strain_mean)},
                     {"strain_max", number(m.strain_max)}, {"bars_at_zero", m.bars_at_zero}, {"bars", m.bars}};
          if (m.E_P) pm["E_P"] = number(*m.E_P);
          if (m.E_P_relative) pm["E_P_relative"] = number(*m.E_P_relative);
          pieces[p.name] = pm;
        }
        row["pieces"] = pieces;
        std::map<std::string, int> kinds;
        for (const RelaxDiagnosis& d : r.diagnoses) ++kinds[d.kind];
        row["diagnoses"] = kinds;
        return row;
      },
      mode_of(mode_name) == RelaxMode::paper ? std::max(3 * args.time_limit + 60, 600) : 3 * args.time_limit + 60);
}

// ---------------------------------------------------------------------------------------------
// warm_start

// One solve's figures for the warm_start rows.
json warm_figures(const RelaxResult& r, double cpu_seconds) {
  const json m = garment_metrics(r);
  // Steps a blocking inequality row cut short (or stopped at once), and steps not taken.
  int blocked = 0, not_taken = 0;
  for (const RelaxIteration& h : r.history) {
    blocked += h.blocked;
    not_taken += h.step_length == 0;
  }
  return {{"iterations", r.iterations}, {"blocked_steps", blocked}, {"steps_not_taken", not_taken}, {"converged", r.converged}, {"time_limited", r.time_limited},
          {"solve_cpu_seconds", cpu_seconds}, {"final_residual_norm2", number(r.final_residual_norm2)},
          {"bars_started_from_strains", r.bars_started_from_strains}, {"E_theta_max", m["E_theta_max"]},
          {"strain_min", m["strain_min"]}, {"E_P_relative", m.value("E_P_relative", json())}};
}

// The garment solved as it is, then with every pressure anchor's target times --warm-change,
// afresh and from the first solve's strains (default mode, the real_meshes caps per solve).
json warm_case(Garment g, const Args& args) {
  return in_child(
      [&] {
        RelaxOptions o;
        o.max_iterations = args.max_iterations;
        o.max_seconds = args.time_limit;
        double cpu_start = cpu_now();
        const RelaxResult first = relax_lengths(g, o);
        json row = {{"first", warm_figures(first, cpu_now() - cpu_start)}};
        for (Piece& piece : g.pieces)
          for (Anchor& a : piece.anchors)
            if (a.target == AnchorTarget::pressure) a.value *= args.warm_change;
        cpu_start = cpu_now();
        const RelaxResult fresh = relax_lengths(g, o);
        row["fresh"] = warm_figures(fresh, cpu_now() - cpu_start);
        for (size_t p = 0; p < g.pieces.size(); ++p) g.pieces[p].strains = first.pieces[p].strains;
        o.start = RelaxStart::piece_strains;
        cpu_start = cpu_now();
        const RelaxResult warm = relax_lengths(g, o);
        row["warm"] = warm_figures(warm, cpu_now() - cpu_start);
        // Both may end at different local optima: how far apart their objectives are.
        if (fresh.final_residual_norm2 > 0)
          row["objective_warm_over_fresh"] = number(warm.final_residual_norm2 / fresh.final_residual_norm2);
        return row;
      },
      3 * (3 * args.time_limit + 60));
}

json case_entry(const RealCase& c) {
  json e = {{"mesh", c.name}};
  if (!c.skipped.empty()) {
    e["skipped"] = c.skipped;
    return e;
  }
  int faces = 0, vertices = 0, bars = 0;
  json pieces = json::array();
  for (const Piece& p : c.garment.pieces) {
    faces += p.mesh.face_count(), vertices += p.mesh.vertex_count(), bars += p.topology.edge_count();
    pieces.push_back(p.name);
  }
  e["source"] = c.source;
  e["pieces"] = pieces;
  e["seams"] = c.garment.seams.size();
  e["faces"] = faces;
  e["vertices"] = vertices;
  e["bars"] = bars;
  e["prepare_seconds"] = c.prepare_seconds;
  return e;
}

// ---------------------------------------------------------------------------------------------
// output

std::string yes_no(const json& row, const char* key) {
  if (!row.contains(key) || !row[key].is_boolean()) return "-";
  return row[key].get<bool>() ? "yes" : "no";
}

std::string caps(const Args& args) {
  return "caps per solve: " + std::to_string(args.max_iterations) + " iterations, " + std::to_string(args.time_limit) +
         " s (real meshes, default mode's max_seconds), " + std::to_string(args.paper_time_limit) + " s CPU (cylinders)";
}

void print_tables(const json& results, const Args& args) {
  std::printf("\n%s\n", caps(args).c_str());
  if (results.contains("paper_result")) {
    std::printf("\npaper_result: half-shell cylinder, s = %.2f, %.0f Pa, one anchor (paper: 269.32 mm at R = 54.75, "
                "305.33 mm at R = 64.75)\n", paper_s, paper_pressure);
    std::printf("%-8s %6s %5s %6s %4s %5s %10s %10s %8s %8s %7s\n", "mode", "R_mm", "edge", "faces", "it", "conv", "anchor_C0",
                "mean_C0", "strain", "vs_paper", "cpu_s");
    for (const json& r : results["paper_result"]) {
      std::printf("%-8s %6.2f %5.1f %6s %4s %5s %10s %10s %8s %8s %7s%s\n", r["mode"].get<std::string>().c_str(),
                  r["radius"].get<double>(), r["edge"].get<double>(), fmt(r.value("faces", json()), "%.0f").c_str(),
                  fmt(r.value("iterations", json()), "%.0f").c_str(), yes_no(r, "converged").c_str(),
                  fmt(r.value("anchor_circumference", json()), "%.2f").c_str(),
                  fmt(r.value("mean_circumference", json()), "%.2f").c_str(), fmt(r.value("strain", json()), "%.4f").c_str(),
                  fmt(r.value("difference_to_paper", json()), "%+.3f").c_str(), fmt(r.value("cpu_seconds", json()), "%.1f").c_str(),
                  r.contains("error") ? ("  " + r["error"].get<std::string>()).c_str() : "");
    }
  }
  if (results.contains("real_meshes")) {
    std::printf("\nreal_meshes: paper mode against Table 1 (s = 1), default mode against E_theta_max <= 1e-9 and eps >= 0\n");
    for (const json& e : results["real_meshes"]["meshes"])
      std::printf("  %-18s %s\n", e["mesh"].get<std::string>().c_str(),
                  e.contains("skipped") ? ("SKIPPED: " + e["skipped"].get<std::string>()).c_str()
                                        : (e["source"].get<std::string>() + ", " + std::to_string(e["faces"].get<int>()) +
                                           " faces, " + std::to_string(e["bars"].get<int>()) + " bars")
                                              .c_str());
    std::printf("%-18s %-7s %2s %4s %4s %5s %4s %9s %9s %9s %9s %7s %9s %9s %9s %9s %9s %5s %6s %4s\n", "mesh", "mode", "an", "it",
                "conv", "stall", "ip", "stat", "Eth_max", "Eth_mean", "E_F", "E_F_rel", "E_P", "E_P_rel", "eps_min", "eps_mean", "eps_max", "zero", "cpu_s",
                "met");
    std::printf("(paper mode: met = Table 1 with E_F as eq. 22's sum over nodes; met/node, after it, with E_F as the mean over\n"
                " nodes, the reading this project reports in, which issue 6 has not confirmed: docs/solver.md)\n");
    for (const json& r : results["real_meshes"]["runs"]) {
      const json m = r.value("metrics", json::object());
      const int ip = r.value("interior_point_from", -1);
      std::printf("%-18s %-7s %2d %4s %4s %5s %4s %9s %9s %9s %9s %7s %9s %9s %9s %9s %9s %5s %6s %4s%s%s\n",
                  r["mesh"].get<std::string>().c_str(), r["mode"].get<std::string>().c_str(), r["anchors"].get<int>(),
                  fmt(r.value("iterations", json()), "%.0f").c_str(), yes_no(r, "converged").c_str(), yes_no(r, "stalled").c_str(),
                  ip > 0 ? std::to_string(ip).c_str() : "-", fmt(r.value("final_stationarity", json())).c_str(),
                  fmt(m.value("E_theta_max", json())).c_str(), fmt(m.value("E_theta_mean", json())).c_str(),
                  fmt(m.value("E_F", json())).c_str(), fmt(m.value("E_F_relative", json()), "%.3f").c_str(),
                  fmt(m.value("E_P", json())).c_str(),
                  fmt(m.value("E_P_relative", json())).c_str(), fmt(m.value("strain_min", json())).c_str(),
                  fmt(m.value("strain_mean", json())).c_str(), fmt(m.value("strain_max", json())).c_str(),
                  fmt(m.value("bars_at_zero", json()), "%.0f").c_str(), fmt(r.value("cpu_seconds", json()), "%.1f").c_str(),
                  r.contains("criterion") ? (r["criterion"]["met"].get<bool>() ? "yes" : "no") : "-",
                  (r.contains("criterion_per_node")
                       ? std::string(" E_F/node ") + fmt(m.value("E_F_per_node", json())) + ", met/node " +
                             (r["criterion_per_node"]["met"].get<bool>() ? "yes" : "no")
                       : std::string())
                      .c_str(),
                  r.contains("error") ? ("  " + r["error"].get<std::string>()).c_str() : "");
    }
  }
  if (results.contains("warm_start")) {
    std::printf("\nwarm_start: default mode, every pressure x %.3g, afresh and from the first solve's strains\n",
                args.warm_change);
    std::printf("%-18s %2s %6s %6s %6s %8s %8s %7s %10s %5s\n", "mesh", "an", "it_1st", "it_new", "it_wrm", "cpu_new",
                "cpu_wrm", "ratio", "obj_w/new", "ok");
    for (const json& r : results["warm_start"]) {
      if (r.contains("skipped")) {
        std::printf("%-18s SKIPPED: %s\n", r["mesh"].get<std::string>().c_str(), r["skipped"].get<std::string>().c_str());
        continue;
      }
      const json f = r.value("fresh", json::object()), w = r.value("warm", json::object());
      // Converged, exactly flat and tensile (a figure written as null, not finite, is not).
      const auto good = [](const json& x) {
        const auto at = [&](const char* key, double otherwise) {
          return x.contains(key) && x[key].is_number() ? x[key].get<double>() : otherwise;
        };
        return x.value("converged", false) && at("E_theta_max", 1.0) <= 1e-9 && at("strain_min", -1.0) >= 0;
      };
      const double cf = f.value("solve_cpu_seconds", 0.0), cw = w.value("solve_cpu_seconds", 0.0);
      std::printf("%-18s %2d %6s %6s %6s %8.2f %8.2f %7s %10s %5s%s\n", r["mesh"].get<std::string>().c_str(),
                  r["anchors"].get<int>(), fmt(r.value("first", json::object()).value("iterations", json()), "%.0f").c_str(),
                  fmt(f.value("iterations", json()), "%.0f").c_str(), fmt(w.value("iterations", json()), "%.0f").c_str(), cf,
                  cw, cf > 0 ? fmt(json(cw / cf), "%.2f").c_str() : "-",
                  fmt(r.value("objective_warm_over_fresh", json()), "%.6f").c_str(),
                  good(r.value("first", json::object())) && good(f) && good(w) ? "yes" : "no",
                  r.contains("error") ? ("  " + r["error"].get<std::string>()).c_str() : "");
    }
  }
  std::printf("results: %s\n", fs::absolute(args.out).string().c_str());
}

Args parse_args(int argc, char** argv) {
  Args args;
  CLI::App app{"bench_acceptance: the solver's acceptance figures (issue 6, acceptance 2 and 4); docs/performance.md "
               "explains the sections, the caps and the fields"};
  const auto names = [&](const char* name, std::vector<std::string>& values, std::vector<std::string> allowed, const char* help) {
    app.add_option(name, values, help)->delimiter(',')->check(CLI::IsMember(std::move(allowed)))->capture_default_str();
  };
  const auto reals = [&](const char* name, std::vector<double>& values, const char* help) {
    app.add_option(name, values, help)->delimiter(',')->check(CLI::PositiveNumber)->capture_default_str();
  };
  names("--sections", args.sections, {"paper_result", "real_meshes", "warm_start"}, "what to measure");
  reals("--radii", args.radii, "paper_result's cylinder radii, mm");
  reals("--edges", args.edges, "paper_result's edge lengths, mm");
  names("--meshes", args.meshes, {"leg", "liner", "socks", "forearm_two_piece", "knee_sleeve"}, "real_meshes' garments");
  names("--modes", args.modes, {"paper", "default"}, "the solver's modes");
  app.add_option("--anchors", args.anchors, "real_meshes' anchor counts")
      ->delimiter(',')
      ->check(CLI::IsMember({0, 1, 3, 4}))
      ->capture_default_str();
  app.add_option("--max-iterations", args.max_iterations, "per solve")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--time-limit", args.time_limit, "seconds per real-mesh solve")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--paper-time-limit", args.paper_time_limit, "CPU seconds per cylinder solve")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--leg-faces", args.leg_faces, "the leg remeshed to about this many faces (0: as in the file)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--leg-scale", args.leg_scale, "mm per unit of the leg's file")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--anchor-strain-scale", args.anchor_strain_scale, "the anchors ask the pressures of this times their uniform strains")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--initial-strain", args.initial_strain, "paper mode's start (unset: its own)")
      ->check(CLI::PositiveNumber & CLI::Range(0.0, 10.0));
  app.add_option("--warm-change", args.warm_change, "warm_start: the factor on every pressure anchor's target")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--out", args.out, "the JSON results")->capture_default_str();
  app.add_option("--shared", args.shared, "the folder of the shared meshes")->capture_default_str();
  bench::parse_or_exit(app, argc, argv);
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  json results = {{"benchmark", "solver acceptance (issue 6: acceptance 2 and 4)"}, {"versions", library_versions()}};
  results["machine"] = bench::machine_info();
  results["settings"] = {{"sections", args.sections}, {"radii", args.radii}, {"edges", args.edges}, {"meshes", args.meshes},
                         {"modes", args.modes}, {"anchors", args.anchors}, {"max_iterations", args.max_iterations},
                         {"time_limit_seconds", args.time_limit}, {"paper_time_limit_seconds", args.paper_time_limit},
                         {"leg_faces", args.leg_faces}, {"leg_scale_mm_per_unit", args.leg_scale},
                         {"anchor_strain_scale", args.anchor_strain_scale},
                         {"initial_strain", args.initial_strain ? json(*args.initial_strain) : json()},
                         {"warm_change", args.warm_change},
                         {"caps", caps(args)}};
  auto save = [&] { bench::write_json_or_exit("bench_acceptance", args.out, results); };
  try {
    if (wanted(args.sections, "paper_result")) {
      results["paper_result"] = json::array();
      for (double radius : args.radii)
        for (double edge : args.edges)
          for (const auto& mode : args.modes) {
            std::cerr << "paper_result R " << radius << " edge " << edge << " " << mode << "\n";
            results["paper_result"].push_back(paper_case(radius, edge, mode, args));
            save();
          }
    }
    if (wanted(args.sections, "real_meshes")) {
      results["real_meshes"] = {{"meshes", json::array()}, {"runs", json::array()}};
      for (const auto& name : args.meshes) {
        std::cerr << name << ": preparing\n";
        const RealCase c = name == "leg" ? prepare_leg(args) : prepare_scene(name, args);
        results["real_meshes"]["meshes"].push_back(case_entry(c));
        save();
        if (!c.skipped.empty()) {
          std::cerr << c.skipped << "\n";
          continue;
        }
        for (const auto& mode : args.modes)
          for (int count : args.anchors) {
            std::cerr << name << " " << mode << " " << count << " anchors\n";
            Garment g = c.garment;
            if (mode == "paper") g.material.s = 1.0;  // as in the paper's Table 1 runs
            json row;
            try {
              // Placed here, not in the child, so that a row stopped at the limit still says where.
              json anchors = add_anchors(g, count, mode_of(mode), args.anchor_strain_scale);
              row = real_case(g, mode, args);
              row["anchor_list"] = anchors;
            } catch (const Error& e) {
              row = {{"error", bench::error_text(e)}};
            }
            row["mesh"] = name;
            row["mode"] = mode;
            row["anchors"] = count;
            results["real_meshes"]["runs"].push_back(row);
            save();
          }
      }
    }
    if (wanted(args.sections, "warm_start")) {
      results["warm_start"] = json::array();
      for (const auto& name : args.meshes) {
        std::cerr << name << ": preparing (warm_start)\n";
        const RealCase c = name == "leg" ? prepare_leg(args) : prepare_scene(name, args);
        if (!c.skipped.empty()) {
          std::cerr << c.skipped << "\n";
          results["warm_start"].push_back({{"mesh", name}, {"skipped", c.skipped}});
          continue;
        }
        for (int count : args.anchors) {
          if (count == 0) continue;  // nothing to change without a pressure anchor
          std::cerr << name << " warm_start " << count << " anchors\n";
          Garment g = c.garment;
          json row;
          try {
            json anchors = add_anchors(g, count, RelaxMode::standard, args.anchor_strain_scale);
            row = warm_case(g, args);
            row["anchor_list"] = anchors;
          } catch (const Error& e) {
            row = {{"error", bench::error_text(e)}};
          }
          row["mesh"] = name;
          row["anchors"] = count;
          results["warm_start"].push_back(row);
          save();
        }
      }
    }
  } catch (const Error& e) {
    save();
    std::cerr << "bench_acceptance: " << to_string(e.code()) << ": " << e.message() << "\n  " << e.hint() << "\n";
    return 1;
  }
  save();
  print_tables(results, args);
  return 0;
}

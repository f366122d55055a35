// Run time against error, for both solver modes and a range of tolerances, on three kinds of
// mesh (an analytic cylinder, the OpenLimb leg, a MakeHuman lower leg) remeshed to several
// sizes; and, on the same meshes, CGAL's LSCM for comparison.
//
// Every measured run (one solve + flattening, or one LSCM) happens in a forked child process,
// so that its peak memory (the child's maxrss) is its own and a run that hangs or crashes costs
// only its own row. The parent only prepares meshes (import, cut, remesh) and writes the JSON.
//
// Usage: bench_pattern [--sizes 1000,10000,100000] [--meshes cylinder,leg,body]
//                      [--tolerances 1e-3,1e-6,1e-9,1e-12] [--modes default,paper]
//                      [--full-tolerance-max-faces 2000] [--max-iterations 40]
//                      [--time-limit 60] [--out bench_results.json] [--shared DIR]
// Prints a short table last (CPU seconds: on a shared machine wall times include waiting; the
// JSON has both). docs/performance.md explains the fields.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench_args.h"
#include "bench_child.h"
#include "bench_clock.h"
#include "bench_text.h"
#include "pattern/error.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/flatten/lscm.h"
#include "pattern/flatten/pattern_metrics.h"
#include "pattern/garment.h"
#include "pattern/io/import_mesh.h"
#include "pattern/mesh/cut.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "pattern/mesh/remesh.h"
#include "pattern/mesh/sew.h"
#include "pattern/report.h"
#include "pattern/solve/relax.h"
#include "pattern/solve/relax_model.h"
#include "pattern/solve/sparse_cholesky.h"
#include "support/garment_fixtures.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace pattern;

namespace {

using bench::cpu_now;
using bench::fmt;
using bench::in_child;
using bench::now_seconds;
using bench::number;
using bench::remesh_to;

struct Args {
  std::vector<int> sizes{1000, 10000, 100000};
  std::vector<std::string> meshes{"cylinder", "leg", "body"};
  std::vector<double> tolerances{1e-3, 1e-6, 1e-9, 1e-12};
  std::vector<std::string> modes{"default", "paper"};
  int full_tolerance_max_faces = 2000;
  int max_iterations = 40;  // per solve, both modes (the solver's own default is 500)
  int time_limit = 60;  // seconds per child run (a solve + flattening, or one LSCM)
  fs::path out = "bench_results.json";
  fs::path shared = PATTERN_SHARED_MESHES;
};

// A prepared benchmark mesh: one piece, plus what is known about its answer.
struct Case {
  std::string mesh;  // "cylinder", "leg", "body"
  int target_faces = 0;
  TriangleMesh triangles;
  std::optional<double> analytic_strain;  // the cylinder's exact strain under its anchor
  Vec3 anchor_point = Vec3::Zero();
  double anchor_pressure = 50.0;  // Pa
  double prepare_seconds = 0;
  std::string source;
};

constexpr double cylinder_radius = 54.75, cylinder_height = 200.0, stiffness = 10.04;

Garment make_garment(const Case& c, RelaxMode mode) {
  Garment g;
  g.pieces.push_back(make_piece(c.mesh, c.triangles));
  g.material.stiffness = stiffness;
  g.material.pressure_model = mode == RelaxMode::paper ? PressureModel::paper : PressureModel::membrane;
  sew_coincident_boundaries(g, SewOptions{});  // the cylinder's cut sews to itself; the others have no seam
  testing::add_anchor(g, 0, c.anchor_point, c.anchor_pressure);
  return g;
}

// A mid-height point on the surface at the largest x: a shin, a calf, a cylinder's side.
Vec3 side_point(const TriangleMesh& mesh, int axis) {
  double lo = 1e300, hi = -1e300;
  for (const auto& p : mesh.positions) lo = std::min(lo, p[axis]), hi = std::max(hi, p[axis]);
  const double mid = 0.5 * (lo + hi), band = 0.05 * (hi - lo);
  Vec3 best = mesh.positions[0];
  double best_x = -1e300;
  for (const auto& p : mesh.positions)
    if (std::abs(p[axis] - mid) < band && p.x() > best_x) best_x = p.x(), best = p;
  return best;
}

// The largest connected part of `mesh`, on the side of the plane its normal points to.
TriangleMesh clipped_part(const TriangleMesh& mesh, const CutPlane& plane, const Vec3& near) {
  const TriangleMesh clipped = clip_by_plane(mesh, plane, 1e-6);
  const Topology topo = build_topology(clipped, "clipped");
  // The component nearest to `near`.
  int best_face = 0;
  double best = 1e300;
  for (int f = 0; f < clipped.face_count(); ++f) {
    const auto& t = clipped.triangles[f];
    const Vec3 c = (clipped.positions[t[0]] + clipped.positions[t[1]] + clipped.positions[t[2]]) / 3.0;
    if ((c - near).squaredNorm() < best) best = (c - near).squaredNorm(), best_face = f;
  }
  std::vector<int> faces;
  for (int f = 0; f < clipped.face_count(); ++f)
    if (topo.face_component[f] == topo.face_component[best_face]) faces.push_back(f);
  return extract_faces(clipped, faces).mesh;
}

Case prepare(const std::string& kind, int faces, const Args& args) {
  const double start = now_seconds();
  Case c;
  c.mesh = kind;
  c.target_faces = faces;
  if (kind == "cylinder") {
    CylinderSpec spec;
    spec.radius = cylinder_radius;
    spec.height = cylinder_height;
    spec.edge_length = std::sqrt(4.0 * M_PI * cylinder_radius * cylinder_height / faces);
    c.triangles = make_cylinder_cut_open(spec);
    // Laplace: p = k eps / R for a uniformly stretched membrane (p in Pa, R in m, k in N/m).
    c.analytic_strain = c.anchor_pressure * (cylinder_radius / 1000.0) / stiffness;
    c.anchor_point = Vec3(cylinder_radius, 0.0, cylinder_height / 2);
    c.source = "make_cylinder_cut_open(r = 54.75 mm, h = 200 mm)";
  } else if (kind == "leg") {
    // OpenLimbTT's mean residual limb, normalised to the tibia length: taken as 360 mm.
    ImportOptions options;
    options.scale = 360.0;
    const auto imported = import_mesh(args.shared / "openlimb" / "Mean_Skin_Shape.stl", options);
    c.triangles = remesh_to(imported.mesh, faces, "leg");
    c.anchor_point = side_point(c.triangles, 2);
    c.source = "openlimb/Mean_Skin_Shape.stl x 360 mm";
  } else if (kind == "body") {
    // MakeHuman's female body (dm), cut below the knee: the left lower leg and foot, a disk.
    ImportOptions options;
    options.scale = 100.0;
    const auto imported = import_mesh(args.shared / "makehuman-assets" / "female_generic.obj", options);
    double lo = 1e300, hi = -1e300;
    for (const auto& p : imported.mesh.positions) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
    CutPlane plane;
    plane.point = Vec3(0, lo + 0.28 * (hi - lo), 0);
    plane.normal = -Vec3::UnitY();
    const TriangleMesh leg = clipped_part(imported.mesh, plane, Vec3(1000, lo, 0));
    c.triangles = remesh_to(leg, faces, "body");
    c.anchor_point = side_point(c.triangles, 1);
    c.source = "makehuman-assets/female_generic.obj (dm), below y = 28% of the height, x > 0 leg";
  } else {
    throw Error(ErrorCode::bad_usage, "unknown benchmark mesh " + kind, "use cylinder, leg or body");
  }
  c.prepare_seconds = now_seconds() - start;
  return c;
}

json lscm_run(const Case& c) {
  return in_child(
      [&] {
        const Topology topo = build_topology(c.triangles, c.mesh);
        const double start = now_seconds(), cpu_start = cpu_now();
        const BaselineResult r = lscm_layout(c.triangles, topo, LscmOptions{}, c.mesh);
        const double seconds = now_seconds() - start, cpu_seconds = cpu_now() - cpu_start;
        // How far LSCM is from isometric, for the record: E_L against the 3D lengths.
        const auto lengths = edge_lengths(c.triangles, topo);
        return json{{"seconds", seconds}, {"cpu_seconds_lscm", cpu_seconds}, {"cgal_seconds", r.seconds}, {"E_L_vs_3d", number(length_error(topo, r.positions, lengths))}};
      },
      600);
}

// One analyse + factorise of the normal matrix J^T W J of the first iteration: the cost the
// solver pays (at least) once per iteration.
double factorization_seconds(const Garment& g, RelaxMode mode) {
  RelaxModelOptions mo;
  mo.mode = mode;
  const RelaxModel model = build_relax_model(g, mo);
  const RelaxVariables vars = mode == RelaxMode::paper ? RelaxVariables::root : RelaxVariables::strain;
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(model.bar_count, mode == RelaxMode::paper ? 0.3 : 0.05);
  const RowEvaluation rows = evaluate_rows(model, x, vars);
  Eigen::SparseMatrix<double> jw = rows.weight.asDiagonal() * rows.jacobian;
  Eigen::SparseMatrix<double> normal = (jw.transpose() * jw).pruned();
  Eigen::SparseMatrix<double> shift(normal.rows(), normal.cols());
  shift.setIdentity();
  const double mean_diag = normal.diagonal().mean();
  normal += shift * (1e-9 * (mean_diag > 0 ? mean_diag : 1.0));
  SparseCholesky cholesky;
  const double start = now_seconds();
  cholesky.factorize(normal, "benchmark normal matrix");
  return now_seconds() - start;
}

json solve_run(const Case& c, const std::string& mode_name, double tolerance, const Args& args, std::optional<double> lscm_seconds,
              std::optional<double> lscm_cpu) {
  json row = in_child(
      [&] {
        const RelaxMode mode = mode_name == "paper" ? RelaxMode::paper : RelaxMode::standard;
        const Garment g = make_garment(c, mode);
        json row = {{"mode", mode_name}, {"tolerance", tolerance}};
        row["factorization_seconds"] = factorization_seconds(g, mode);
        RelaxOptions options;
        options.mode = mode;
        options.tolerance = tolerance;
        options.max_iterations = args.max_iterations;
        double start = now_seconds();
        double cpu_start = cpu_now();
        const RelaxResult r = relax_lengths(g, options);
        const double solve_seconds = now_seconds() - start;
        row["solve_seconds"] = solve_seconds;
        row["solve_cpu_seconds"] = cpu_now() - cpu_start;
        row["iterations"] = r.iterations;
        row["converged"] = r.converged;
        row["projected_flat"] = r.projected_flat;  // default mode: replaced by flat tensile lengths at the end
        row["interior_point_from"] = r.interior_point_from;  // default mode: where the barrier took over the bounds
        row["final_delta_norm2"] = number(r.final_delta_norm2);
        row["backend"] = r.backend;
        const RelaxMetrics& m = r.pieces.at(0).metrics;
        row["E_theta_max"] = number(m.E_theta_max);
        row["E_theta_mean"] = number(m.E_theta_mean);
        row["E_F"] = number(m.E_F);
        if (m.E_P) row["E_P"] = number(*m.E_P);
        if (m.E_P_relative) row["E_P_relative"] = number(*m.E_P_relative);
        row["strain_min"] = number(m.strain_min);
        row["strain_mean"] = number(m.strain_mean);
        row["strain_max"] = number(m.strain_max);
        row["diagnoses"] = r.diagnoses.size();
        if (c.analytic_strain) {
          double worst = 0;
          for (double e : r.pieces[0].strains) worst = std::max(worst, std::abs(e - *c.analytic_strain));
          row["analytic_strain"] = *c.analytic_strain;
          row["strain_error_max"] = number(worst);
          row["strain_error_relative"] = number(worst / *c.analytic_strain);
          // Hoop bars (within 30 degrees of the circumference) and axial bars, separately: Laplace
          // fixes only the hoop tension, so the uniform strain is one answer among several.
          const Piece& piece = g.pieces[0];
          double hoop = 0, axial = 0;
          int n_hoop = 0, n_axial = 0;
          for (int e = 0; e < piece.topology.edge_count(); ++e) {
            const Vec3 d = piece.mesh.positions[piece.topology.edges[e][1]] - piece.mesh.positions[piece.topology.edges[e][0]];
            const double axial_share = std::abs(d.z()) / d.norm();
            if (axial_share < 0.5) hoop += r.pieces[0].strains[e], ++n_hoop;
            else if (axial_share > 0.866) axial += r.pieces[0].strains[e], ++n_axial;
          }
          if (n_hoop) row["hoop_strain_mean"] = number(hoop / n_hoop);
          if (n_axial) row["axial_strain_mean"] = number(axial / n_axial);
        }
        json history = json::array();
        for (const auto& it : r.history) history.push_back({number(it.delta_norm2), number(it.residual_norm2), number(it.max_angle_defect)});
        row["history"] = history;  // [delta_norm2, residual_norm2, max_angle_defect] per iteration
        start = now_seconds();
        cpu_start = cpu_now();
        const Piece& piece = g.pieces[0];
        const FlattenResult flat = flatten_from_lengths(piece.mesh, piece.topology, r.pieces[0].rest_lengths);
        const double flatten_seconds = now_seconds() - start;
        row["flatten_seconds"] = flatten_seconds;
        row["flatten_cpu_seconds"] = cpu_now() - cpu_start;
        row["solve_plus_flatten_cpu_seconds"] = row["solve_cpu_seconds"].get<double>() + row["flatten_cpu_seconds"].get<double>();
        row["E_L"] = number(flat.length_error);
        row["flipped_triangles"] = flat.layout.flipped_triangles;
        row["solve_plus_flatten_seconds"] = solve_seconds + flatten_seconds;
        if (lscm_seconds && *lscm_seconds > 0) row["ratio_to_lscm"] = (solve_seconds + flatten_seconds) / *lscm_seconds;
        if (lscm_cpu && *lscm_cpu > 0) row["cpu_ratio_to_lscm"] = row["solve_plus_flatten_cpu_seconds"].get<double>() / *lscm_cpu;
        return row;
      },
      args.time_limit);
  row["mode"] = mode_name;  // also on rows whose child timed out or crashed
  row["tolerance"] = tolerance;
  return row;
}

// For tolerances that were not run on their own: the iteration at which the tightest run's
// ||delta||^2 first dropped below them, and its time pro rata.
json from_history(const json& tight, const std::string& mode, double tolerance) {
  json row = {{"mode", mode}, {"tolerance", tolerance}, {"from_history", true}};
  if (!tight.is_object() || !tight.contains("history")) return row;
  const auto& h = tight["history"];
  int k = -1;
  for (size_t i = 0; i < h.size(); ++i)
    if (h[i][0].is_number() && h[i][0].get<double>() < tolerance) {
      k = static_cast<int>(i) + 1;
      break;
    }
  row["converged"] = k > 0;
  if (k > 0 && tight.value("iterations", 0) > 0) {
    row["iterations"] = k;
    row["solve_seconds"] = tight["solve_seconds"].get<double>() * k / tight["iterations"].get<double>();
  }
  return row;
}

// Least-squares slope of log(time) against log(faces).
std::optional<double> fit_exponent(const std::vector<std::pair<double, double>>& points) {
  if (points.size() < 2) return std::nullopt;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [f, t] : points) {
    const double x = std::log(f), y = std::log(t);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double n = static_cast<double>(points.size());
  const double d = n * sxx - sx * sx;
  if (std::abs(d) < 1e-12) return std::nullopt;
  return (n * sxy - sx * sy) / d;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"bench_pattern: run time against error, both solver modes, on three kinds of mesh (docs/performance.md)"};
  app.add_option("--sizes", args.sizes, "face counts")->delimiter(',')->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--meshes", args.meshes, "kinds of mesh")
      ->delimiter(',')
      ->check(CLI::IsMember({"cylinder", "leg", "body"}))
      ->capture_default_str();
  app.add_option("--tolerances", args.tolerances, "the solver's tolerances")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--modes", args.modes, "the solver's modes")->delimiter(',')->check(CLI::IsMember({"default", "paper"}))->capture_default_str();
  app.add_option("--full-tolerance-max-faces", args.full_tolerance_max_faces, "the largest mesh solved at every tolerance")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--max-iterations", args.max_iterations, "per solve")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--time-limit", args.time_limit, "seconds per child run")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--out", args.out, "the JSON results")->capture_default_str();
  app.add_option("--shared", args.shared, "the folder of the shared meshes")->capture_default_str();
  bench::parse_or_exit(app, argc, argv);
  std::sort(args.tolerances.begin(), args.tolerances.end(), std::greater<>());
  const double tightest = args.tolerances.back();
  const auto save = [&](const json& value) { bench::write_json_or_exit("bench_pattern", args.out, value); };

  json results = {{"benchmark", "run time against error"}, {"versions", library_versions()}};
  results["machine"] = bench::machine_info();
  results["settings"] = {{"sizes", args.sizes}, {"meshes", args.meshes}, {"modes", args.modes}, {"tolerances", args.tolerances},
                         {"full_tolerance_max_faces", args.full_tolerance_max_faces},
                         {"max_iterations", args.max_iterations}, {"time_limit_seconds", args.time_limit}};
  json cases = json::array();
  for (const auto& kind : args.meshes) {
    // Per mode, the faces and child CPU seconds of its last tightest-tolerance run on this mesh
    // kind: a run that linear growth alone puts over the time limit is not started, and its row
    // says so; it could only have been stopped there (a solve costs at least linear time per
    // iteration; a larger mesh needing fewer iterations has not been seen here).
    struct Cost {
      double faces, cpu_seconds;
    };
    std::map<std::string, Cost> last_cost;
    for (int size : args.sizes) {
      json entry = {{"mesh", kind}, {"target_faces", size}};
      Case c;
      try {
        c = prepare(kind, size, args);
      } catch (const Error& e) {
        entry["error"] = e.message();
        cases.push_back(entry);
        std::cerr << kind << " " << size << ": " << e.message() << "\n";
        continue;
      }
      entry["source"] = c.source;
      entry["faces"] = c.triangles.face_count();
      entry["vertices"] = c.triangles.vertex_count();
      entry["prepare_seconds"] = c.prepare_seconds;
      std::cerr << kind << " " << c.triangles.face_count() << " faces: LSCM" << std::flush;
      entry["lscm"] = lscm_run(c);
      std::optional<double> lscm_seconds;
      std::optional<double> lscm_cpu;
      if (entry["lscm"].contains("seconds")) lscm_seconds = entry["lscm"]["seconds"].get<double>();
      if (entry["lscm"].contains("cpu_seconds_lscm")) lscm_cpu = entry["lscm"]["cpu_seconds_lscm"].get<double>();
      json runs = json::array();
      for (const auto& mode : args.modes) {
        const bool every = c.triangles.face_count() <= args.full_tolerance_max_faces;
        json tight;
        const double faces = c.triangles.face_count();
        if (auto f = last_cost.find(mode); f != last_cost.end()) {
          const double predicted = f->second.cpu_seconds * faces / f->second.faces;
          if (predicted > args.time_limit) {
            std::cerr << ", " << mode << " (skipped)" << std::flush;
            for (double tol : args.tolerances)
              if (every || tol == tightest)
                runs.push_back({{"mode", mode}, {"tolerance", tol},
                                {"error", "not run: at " + std::to_string(static_cast<int>(f->second.faces)) +
                                              " faces it took " + fmt(f->second.cpu_seconds, "%.1f") +
                                              " s of CPU, so even linear growth puts it over the limit of " +
                                              std::to_string(args.time_limit) + " s"},
                                {"predicted_cpu_seconds", predicted}});
            continue;
          }
        }
        for (double tol : args.tolerances) {
          if (!every && tol != tightest) continue;
          std::cerr << ", " << mode << " " << tol << std::flush;
          json row = solve_run(c, mode, tol, args, lscm_seconds, lscm_cpu);
          if (tol == tightest) {
            tight = row;
            if (row.contains("cpu_seconds")) last_cost[mode] = {faces, row["cpu_seconds"].get<double>()};
          }
          runs.push_back(row);
        }
        if (!every)
          for (double tol : args.tolerances)
            if (tol != tightest) runs.push_back(from_history(tight, mode, tol));
      }
      std::cerr << "\n";
      entry["runs"] = runs;
      cases.push_back(entry);
      json partial = results;  // written after every case, so partial results survive a kill
      partial["cases"] = cases;
      save(partial);
    }
  }
  results["cases"] = cases;

  // Cost growth: exponent of (solve + flatten) time against faces, per mesh and mode, at the
  // tightest tolerance; and of LSCM.
  json fits = json::object();
  for (const auto& kind : args.meshes) {
    for (const auto& mode : args.modes) {
      std::vector<std::pair<double, double>> solve, total, cpu;
      for (const auto& e : cases) {
        if (e["mesh"] != kind || !e.contains("runs")) continue;
        for (const auto& r : e["runs"])
          if (r["mode"] == mode && r["tolerance"] == tightest && !r.contains("from_history") && r.contains("solve_seconds")) {
            solve.emplace_back(e["faces"].get<double>(), r["solve_seconds"].get<double>());
            total.emplace_back(e["faces"].get<double>(), r["solve_plus_flatten_seconds"].get<double>());
            cpu.emplace_back(e["faces"].get<double>(), r["solve_plus_flatten_cpu_seconds"].get<double>());
          }
      }
      if (auto k = fit_exponent(solve)) fits[kind][mode]["solve"] = *k;
      if (auto k = fit_exponent(total)) fits[kind][mode]["solve_plus_flatten"] = *k;
      if (auto k = fit_exponent(cpu)) fits[kind][mode]["solve_plus_flatten_cpu"] = *k;
    }
    std::vector<std::pair<double, double>> lscm;
    for (const auto& e : cases)
      if (e["mesh"] == kind && e.contains("lscm") && e["lscm"].contains("seconds"))
        lscm.emplace_back(e["faces"].get<double>(), e["lscm"]["seconds"].get<double>());
    if (auto k = fit_exponent(lscm)) fits[kind]["lscm"] = *k;
  }
  results["time_exponents"] = fits;
  save(results);

  // The short table, last.
  std::printf("\n%-8s %7s %-7s %6s %4s %5s %8s %8s %8s %8s %6s %9s %9s %9s %9s %7s\n", "mesh", "faces", "mode", "tol", "it",
              "conv", "fact_s", "solve_s", "flat_s", "lscm_s", "cpu_rt", "E_theta", "E_L", "E_P", "eps_err", "rss_MB");
  for (const auto& e : cases) {
    if (!e.contains("runs")) {
      std::printf("%-8s %7d  %s\n", e["mesh"].get<std::string>().c_str(), e["target_faces"].get<int>(),
                  e.value("error", std::string("?")).c_str());
      continue;
    }
    for (const auto& r : e["runs"]) {
      if (r.contains("from_history")) continue;
      std::printf("%-8s %7d %-7s %6.0e %4s %5s %8s %8s %8s %8s %6s %9s %9s %9s %9s %7s%s\n", e["mesh"].get<std::string>().c_str(),
                  e["faces"].get<int>(), r["mode"].get<std::string>().c_str(), r["tolerance"].get<double>(),
                  r.contains("iterations") ? std::to_string(r["iterations"].get<int>()).c_str() : "-",
                  r.contains("converged") ? (r["converged"].get<bool>() ? "yes" : "NO") : "-", fmt(r.value("factorization_seconds", json())).c_str(),
                  fmt(r.value("solve_cpu_seconds", json())).c_str(), fmt(r.value("flatten_cpu_seconds", json())).c_str(),
                  fmt(e["lscm"].value("cpu_seconds_lscm", json())).c_str(), fmt(r.value("cpu_ratio_to_lscm", json()), "%.2f").c_str(),
                  fmt(r.value("E_theta_max", json())).c_str(), fmt(r.value("E_L", json())).c_str(), fmt(r.value("E_P", json())).c_str(),
                  fmt(r.value("strain_error_max", json())).c_str(), fmt(r.value("peak_rss_mb", json()), "%.0f").c_str(),
                  r.contains("error") ? ("  " + r["error"].get<std::string>()).c_str() : "");
    }
  }
  std::printf("time exponents (faces^k, tightest tolerance): %s\n", fits.dump().c_str());
  std::printf("results: %s\n", fs::absolute(args.out).string().c_str());
  return 0;
}

// The default-mode solve on the solver tests' half-shell cylinder (two half-shells sewn along
// their straight sides, one pressure anchor), with CGAL's LSCM on the same pieces in the same
// process: the quick before/after instrument for solver speed (docs/performance.md).
//
// Usage: relax_timing [--faces 10000] [--max-iterations 40] [--smoothing 0.1] [--no-flatten] [--no-lscm]
// Prints one JSON object: faces, bars, LSCM seconds (both pieces), solve and flatten seconds
// (wall and CPU), iterations, convergence, and `strain_hash`, a hash of the solved strains' bit
// patterns, so that two runs (or two builds) can be compared for bit-identical results.
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench_args.h"
#include "bench_clock.h"
#include "pattern/error.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/flatten/lscm.h"
#include "pattern/garment.h"
#include "pattern/solve/relax.h"
#include "solve/solve_fixtures.h"

using namespace pattern;
using nlohmann::json;

namespace {

using bench::cpu_now;
using bench::now_seconds;

// The solver tests' half_shell_cylinder(50 mm, edge, 50 Pa) at about `faces` faces: a grid of h
// by h squares, each split in two, has 2 area / h^2 faces; the grid rounds to fit the
// circumference and height, so the JSON reports the real count.
Garment half_shell_cylinder(int faces) {
  const double radius = 50.0, height = 100.0;
  return testing::half_shell_cylinder(radius, std::sqrt(2.0 * 2.0 * M_PI * radius * height / faces), 50.0);
}

// FNV-1a over the bit patterns of every strain: equal hashes mean bit-identical strains.
std::uint64_t strain_hash(const RelaxResult& r) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& piece : r.pieces)
    for (const double s : piece.strains) {
      std::uint64_t bits;
      std::memcpy(&bits, &s, sizeof bits);
      for (int k = 0; k < 8; ++k) {
        h ^= (bits >> (8 * k)) & 0xff;
        h *= 1099511628211ull;
      }
    }
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  int faces = 10000, max_iterations = 40;
  bool flatten = true, lscm = true;
  double smoothing = pattern::RelaxOptions{}.smoothing;
  CLI::App app{"relax_timing: the default-mode solve on the half-shell cylinder, with LSCM alongside (one JSON line)"};
  app.add_option("--faces", faces, "about this many faces")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--max-iterations", max_iterations, "the solve's cap")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--smoothing", smoothing, "solver.smoothing")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_flag_callback("--no-flatten", [&] { flatten = false; }, "skip the flattening");
  app.add_flag_callback("--no-lscm", [&] { lscm = false; }, "skip CGAL's LSCM");
  pattern::bench::parse_or_exit(app, argc, argv);
  try {
    const Garment g = half_shell_cylinder(faces);
    json out;
    int total_faces = 0, bars = 0;
    for (const Piece& p : g.pieces) {
      total_faces += p.mesh.face_count();
      bars += p.topology.edge_count();
    }
    out["faces"] = total_faces;
    out["bars"] = bars;
    if (lscm) {
      const double start = now_seconds(), cpu_start = cpu_now();
      for (const Piece& p : g.pieces) lscm_layout(p.mesh, p.topology, LscmOptions{}, p.name);
      out["lscm_seconds"] = now_seconds() - start;
      out["lscm_cpu_seconds"] = cpu_now() - cpu_start;
    }
    RelaxOptions options;
    options.max_iterations = max_iterations;
    options.smoothing = smoothing;
    double start = now_seconds(), cpu_start = cpu_now();
    const RelaxResult r = relax_lengths(g, options);
    out["solve_seconds"] = now_seconds() - start;
    out["solve_cpu_seconds"] = cpu_now() - cpu_start;
    out["iterations"] = r.iterations;
    out["converged"] = r.converged;
    out["final_delta_norm2"] = r.final_delta_norm2;
    out["E_theta_max"] = r.pieces.at(0).metrics.E_theta_max;
    out["strain_hash"] = strain_hash(r);
    out["backend"] = r.backend;
    if (flatten) {
      start = now_seconds();
      cpu_start = cpu_now();
      for (size_t p = 0; p < g.pieces.size(); ++p)
        flatten_from_lengths(g.pieces[p].mesh, g.pieces[p].topology, r.pieces[p].rest_lengths);
      out["flatten_seconds"] = now_seconds() - start;
      out["flatten_cpu_seconds"] = cpu_now() - cpu_start;
    }
    if (lscm && out.contains("flatten_seconds"))
      out["cpu_ratio_to_lscm"] = (out["solve_cpu_seconds"].get<double>() + out["flatten_cpu_seconds"].get<double>()) /
                                 out["lscm_cpu_seconds"].get<double>();
    std::cout << out.dump() << "\n";
  } catch (const Error& e) {
    std::cerr << "relax_timing: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

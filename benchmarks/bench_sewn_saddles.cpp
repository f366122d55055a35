// Default mode's robustness on a family of hard garments: sewn saddle pairs (the solver tests'
// sewn_saddle_pair: a 100 mm saddle and its mirror image, sewn all round), each held by one
// strain anchor. Every piece is curved negatively and sewn on its whole boundary, so flatness
// would need compression under the seams; which of them the active set solves, which switch to
// the interior-point method, and which end unconverged or not flat is not smooth in the
// curvature, the strain or the anchor's place, and it moves with rounding (docs/solver.md,
// "Eighteenth session" and item 20; docs/performance.md explains the fields). A change to the solver's safeguards is judged on the whole family,
// not on the one garment a test holds: this is the instrument.
//
// Usage: bench_sewn_saddles [--edges 8,10,12,15] [--curvatures 0.001,0.0015,0.002,0.0025,0.003,0.004]
//                           [--strains 0.02,0.03,0.05,0.08,0.12] [--positions 0,10,20,30]
//                           [--time-limit 60] [--multipliers conjugate_gradients|minres]
//                           [--out sewn_saddles.json]
// The anchor sits at (x, 0) on the first saddle for each x of --positions (the family is
// symmetric in x). Prints a table per edge length last; the JSON has every run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_args.h"
#include "bench_child.h"
#include "bench_clock.h"
#include "bench_text.h"
#include "pattern/error.h"
#include "pattern/garment.h"
#include "pattern/report.h"
#include "pattern/solve/relax.h"
#include "solve/solve_fixtures.h"

using namespace pattern;
using nlohmann::json;

namespace {

struct Args {
  std::vector<double> edges{8, 10, 12, 15};
  std::vector<double> curvatures{0.001, 0.0015, 0.002, 0.0025, 0.003, 0.004};
  std::vector<double> strains{0.02, 0.03, 0.05, 0.08, 0.12};
  std::vector<double> positions{0, 10, 20, 30};
  int time_limit = 60;  // CPU seconds per solve, in a forked child
  MultiplierSolve multipliers = MultiplierSolve::conjugate_gradients;  // solver.multipliers
  std::string out = "sewn_saddles.json";
};

Args parse_args(int argc, char** argv) {
  Args args;
  CLI::App app{"bench_sewn_saddles: default mode over sewn saddle pairs with one strain anchor "
               "(docs/performance.md, \"Default mode on hard garments\")"};
  const auto list = [&](const char* name, std::vector<double>& values, const char* help, const CLI::Validator& check) {
    app.add_option(name, values, help)->delimiter(',')->check(check)->capture_default_str();
  };
  list("--edges", args.edges, "edge lengths, mm", CLI::PositiveNumber);
  list("--curvatures", args.curvatures, "the saddles' curvatures, 1/mm", CLI::PositiveNumber);
  list("--strains", args.strains, "the anchor's strains", CLI::PositiveNumber);
  list("--positions", args.positions, "the anchor's distances from the centre, mm", CLI::NonNegativeNumber);
  app.add_option("--time-limit", args.time_limit, "CPU seconds per solve, in a forked child")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  std::string multipliers(to_string(args.multipliers));
  app.add_option("--multipliers", multipliers, "how the multipliers are solved (solver.multipliers)")
      ->check(CLI::IsMember({std::string(to_string(MultiplierSolve::conjugate_gradients)),
                             std::string(to_string(MultiplierSolve::minres))}))
      ->capture_default_str();
  app.add_option("--out", args.out, "the JSON results")->capture_default_str();
  bench::parse_or_exit(app, argc, argv);
  if (multipliers == to_string(MultiplierSolve::minres)) args.multipliers = MultiplierSolve::minres;
  return args;
}

json solve_one(double edge, double curvature, double strain, double x, int time_limit, MultiplierSolve multipliers) {
  return bench::in_child(
      [&] {
        SaddleSpec spec;
        spec.curvature = curvature;
        spec.edge_length = edge;
        Garment g = testing::sewn_saddle_pair(spec);
        testing::add_anchor(g, 0, Vec3(x, 0, 0.5 * curvature * x * x), strain, AnchorTarget::strain);
        const double cpu0 = bench::cpu_now();
        RelaxOptions options;
        options.multipliers = multipliers;
        const RelaxResult r = relax_lengths(g, options);
        const double cpu = bench::cpu_now() - cpu0;
        double flatness = 0, strain_min = 0;
        bool first = true;
        for (const auto& p : r.pieces) {
          flatness = std::max(flatness, p.metrics.E_theta_max);
          strain_min = first ? p.metrics.strain_min : std::min(strain_min, p.metrics.strain_min);
          first = false;
        }
        // A switch on breakdowns starts the barrier at theta = 0.01, the going-on after a stall
        // at 1e-6 (DefaultSolve::enter_interior_point).
        std::string switched = "none";
        if (r.interior_point_from >= 0 && r.interior_point_from < static_cast<int>(r.history.size()))
          switched = r.history[r.interior_point_from].barrier == 0.01 ? "breakdowns" : "stall";
        json warnings = json::array();
        for (const auto& w : r.warnings)
          if (w.find("non-Delaunay") == std::string::npos) warnings.push_back(w);
        size_t bars = 0;
        for (const auto& p : r.pieces) bars += p.strains.size();
        return json{{"bars", bars},
                    {"iterations", r.iterations},
                    {"converged", r.converged},
                    {"stalled", r.stalled},
                    {"interior_point_from", r.interior_point_from},
                    {"switched", switched},
                    {"E_theta_max", bench::number(flatness)},
                    {"flat", flatness <= 1e-9},
                    {"strain_min", bench::number(strain_min)},
                    {"objective", bench::number(r.final_residual_norm2)},
                    {"solve_cpu_seconds", cpu},
                    {"warnings", warnings}};
      },
      time_limit);
}

void print_table(const json& runs, const std::vector<double>& edges) {
  std::printf("%6s %5s %6s %9s %5s %10s %6s %8s %8s %8s\n", "edge", "runs", "errors", "converged", "flat",
              "breakdowns", "stall", "it_total", "it_max", "cpu_s");
  for (const double edge : edges) {
    int n = 0, errors = 0, converged = 0, flat = 0, breakdowns = 0, stall = 0, it_total = 0, it_max = 0;
    double cpu = 0;
    for (const auto& r : runs) {
      if (r.at("edge").get<double>() != edge) continue;
      ++n;
      if (!r.contains("iterations")) {  // the child failed or ran out of time (its `error`)
        ++errors;
        continue;
      }
      converged += r.at("converged").get<bool>();
      flat += r.at("flat").get<bool>();
      breakdowns += r.at("switched") == "breakdowns";
      stall += r.at("switched") == "stall";
      it_total += r.at("iterations").get<int>();
      it_max = std::max(it_max, r.at("iterations").get<int>());
      cpu += r.at("solve_cpu_seconds").get<double>();
    }
    std::printf("%6g %5d %6d %9d %5d %10d %6d %8d %8d %8.1f\n", edge, n, errors, converged, flat, breakdowns, stall,
                it_total, it_max, cpu);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  json results = {{"benchmark", "default mode on sewn saddle pairs with one strain anchor"},
                  {"versions", library_versions()},
                  {"machine", bench::machine_info()},
                  {"settings",
                   {{"edges", args.edges},
                    {"curvatures", args.curvatures},
                    {"strains", args.strains},
                    {"positions", args.positions},
                    {"time_limit_cpu_seconds", args.time_limit},
                    {"multipliers", to_string(args.multipliers)}}},
                  {"runs", json::array()}};
  for (const double edge : args.edges) {
    std::cerr << "edge " << edge << " mm\n";
    for (const double curvature : args.curvatures)
      for (const double strain : args.strains)
        for (const double x : args.positions) {
          json row = solve_one(edge, curvature, strain, x, args.time_limit, args.multipliers);
          row["edge"] = edge;
          row["curvature"] = curvature;
          row["anchor_strain"] = strain;
          row["x"] = x;
          results["runs"].push_back(row);
          bench::write_json_or_exit("bench_sewn_saddles", args.out, results);  // a killed run keeps what it measured
        }
  }
  print_table(results["runs"], args.edges);
  std::cout << "results: " << args.out << "\n";
  return 0;
}

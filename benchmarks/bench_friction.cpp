// What the fabric's friction on skin changes (material.friction, pattern/solve/friction_cone.h):
// garments asked a pressure over an area, solved frictionless and with friction, each judged on
// its patterns as cut at one reference friction, so that every row answers the same question:
// where would this garment slip on a skin that holds mu_ref?
//
// Cases: a tapered sleeve (a truncated cone cut along one generator and sewn, radii 60 and
// 45 mm over 100 mm, tan(alpha) = 0.15, 8 mm edges) asked 50 Pa over all of it; and the
// graduated liner (meshes/scenes/liner_graduated.json: 60, 45 and 30 Pa bands) with its
// evenness (1) and with none.
//
// Usage: bench_friction [--frictions 0,1e-6,0.2,0.4,0.6] [--reference 0.4] [--cases sleeve,liner]
//                       [--friction-weight 1] [--friction-margin 0.1] [--rest-metric 0.005]
//                       [--time-limit 300] [--out friction.json] [--scenes DIR]
// The friction 1e-6 is the control: cones that hold nothing, i.e. the frictionless balance at
// the cones' weight, which separates what friction does from what the weight does (since the
// twenty-sixth session it also has the rest metric's rows, on by default with friction:
// --rest-metric sets their weight for every run, 0 the frictionless solve's none).
// Every solve runs in a forked child (bench_child.h). Prints a table last; docs/performance.md
// explains the fields.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench_args.h"
#include "bench_child.h"
#include "bench_clock.h"
#include "bench_scene.h"
#include "bench_text.h"
#include "pattern/error.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/flatten/wear.h"
#include "pattern/garment.h"
#include "pattern/mesh/generate.h"
#include "pattern/report.h"
#include "pattern/solve/relax.h"
#include "support/garment_fixtures.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace pattern;

namespace {

using bench::cpu_now;
using bench::fmt;
using bench::in_child;
using bench::number;

struct Args {
  std::vector<double> frictions{0.0, 1e-6, 0.2, 0.4, 0.6};
  double reference = 0.4;
  double friction_weight = RelaxOptions{}.friction_weight;
  double friction_margin = RelaxOptions{}.friction_margin;
  std::optional<double> rest_metric;  // unset: the solver's default
  std::vector<std::string> cases{"sleeve", "liner"};
  int time_limit = 300;
  fs::path out = "friction.json";
  fs::path scenes = fs::path(PATTERN_SOURCE_DIR) / "meshes" / "scenes";
};

struct Case {
  std::string name;
  std::string source;
  Garment garment;
  std::string skipped;
};

Case tapered_sleeve() {
  Case c;
  c.name = "sleeve";
  c.source = "truncated cone r 60 -> 45 mm over 100 mm (tan alpha 0.15), 8 mm, cut and sewn on one generator, 50 Pa band";
  c.garment = testing::tapered_sleeve();
  testing::add_band(c.garment, "all", -1.0, 101.0, 50.0);
  return c;
}

// The graduated liner as its scene asks it (evenness 1), and the same garment with evenness 0.
std::vector<Case> graduated_liners(const Args& args) {
  Case c;
  c.name = "liner";
  bench::SceneGarment s = bench::scene_garment(args.scenes / "liner_graduated.json",
                                               fs::absolute(args.out).parent_path() / "friction_scene_liner",
                                               {"seams.tag", "anchors.place"});
  c.skipped = s.skipped;
  c.garment = std::move(s.garment);
  c.source = s.source;
  Case even0 = c;
  even0.name = "liner_even0";
  even0.source += ", evenness 0";
  for (PressureRegion& r : even0.garment.pressure_regions) r.evenness = 0.0;
  return {c, even0};
}

json summary_json(const PressureMapSummary& m) {
  return {{"mean_pa", number(m.mean)}, {"p05_pa", number(m.p05)}, {"median_pa", number(m.median)}, {"p95_pa", number(m.p95)},
          {"negative_area_fraction", number(m.negative_area_fraction)}};
}

// One solve at friction `mu`, its patterns judged at the reference friction.
json run(const Case& c, double mu, const Args& args) {
  return in_child(
      [&] {
        Garment g = c.garment;
        g.material.friction = mu;
        RelaxOptions o;
        o.max_seconds = args.time_limit;
        o.friction_weight = args.friction_weight;
        o.friction_margin = args.friction_margin;
        o.rest_metric_smoothing = args.rest_metric;
        const double cpu_start = cpu_now();
        const RelaxResult r = relax_lengths(g, o);
        json row = {{"iterations", r.iterations}, {"converged", r.converged}, {"stalled", r.stalled},
                    {"rest_metric_smoothing", r.rest_metric_smoothing},
                    {"time_limited", r.time_limited}, {"solve_cpu_seconds", cpu_now() - cpu_start}};
        double theta_max = 0, strain_min = 1e300;
        std::vector<std::vector<Vec2>> layouts;
        for (size_t p = 0; p < g.pieces.size(); ++p) {
          theta_max = std::max(theta_max, r.pieces[p].metrics.E_theta_max);
          strain_min = std::min(strain_min, r.pieces[p].metrics.strain_min);
          g.pieces[p].rest_lengths = r.pieces[p].rest_lengths;
          g.pieces[p].strains = r.pieces[p].strains;
          const FlattenResult flat = flatten_from_lengths(g.pieces[p].mesh, g.pieces[p].topology, g.pieces[p].rest_lengths);
          row["length_error_max"] = std::max(row.value("length_error_max", 0.0), flat.length_error);
          layouts.push_back(flat.positions);
        }
        row["E_theta_max"] = number(theta_max);
        row["strain_min"] = number(strain_min);
        // Judged on one skin, whatever friction the solve was told.
        g.material.friction = args.reference;
        std::vector<const std::vector<Vec2>*> pointers;
        for (const auto& l : layouts) pointers.push_back(&l);
        const auto wear = garment_wear_figures(g, pointers);
        const FrictionSummary f = summarize_garment_friction(g, wear);
        row["friction_needed"] = {{"median", number(f.median)}, {"p95", number(f.p95)}, {"max", number(f.max)},
                                  {"beyond_reference_area_fraction", number(f.beyond_friction.value_or(0.0))},
                                  {"mean_excess_traction_pa", number(f.mean_excess.value_or(0.0))},
                                  {"mean_traction_pa", number(f.mean_traction)}};
        json regions = json::array();
        for (const PressureRegion& region : g.pressure_regions) {
          json e = summary_json(summarize_region_pressure_map(g, wear, region));
          e["name"] = region.name;
          e["asked_pa"] = region.value;
          regions.push_back(e);
        }
        row["regions"] = regions;
        return row;
      },
      3 * args.time_limit + 60);
}

void print_table(const json& results, const Args& args) {
  std::printf("\nfriction: solved at mu, judged at mu_ref = %.2f on the patterns as cut (default mode)\n", args.reference);
  for (const json& c : results["cases"])
    std::printf("  %-12s %s\n", c["case"].get<std::string>().c_str(),
                c.contains("skipped") ? ("SKIPPED: " + c["skipped"].get<std::string>()).c_str()
                                      : c["source"].get<std::string>().c_str());
  std::printf("%-12s %5s %4s %4s %7s %7s %7s %7s %8s %8s %9s  %s\n", "case", "mu", "it", "conv", "cpu_s", "fr_med", "fr_p95",
              "beyond", "excess", "Eth_max", "eps_min", "regions: mean (5 % .. 95 %) Pa");
  for (const json& r : results["runs"]) {
    std::string regions;
    for (const json& e : r.value("regions", json::array()))
      regions += fmt(e["mean_pa"], "%.1f") + " (" + fmt(e["p05_pa"], "%.1f") + ".." + fmt(e["p95_pa"], "%.1f") + ") ";
    const json f = r.value("friction_needed", json::object());
    std::printf("%-12s %5.2g %4s %4s %7s %7s %7s %7s %8s %8s %9s  %s%s\n", r["case"].get<std::string>().c_str(),
                r["friction"].get<double>(), fmt(r.value("iterations", json()), "%.0f").c_str(),
                r.value("converged", false) ? "yes" : "no", fmt(r.value("solve_cpu_seconds", json()), "%.1f").c_str(),
                fmt(f.value("median", json())).c_str(), fmt(f.value("p95", json())).c_str(),
                fmt(f.value("beyond_reference_area_fraction", json()), "%.3f").c_str(),
                fmt(f.value("mean_excess_traction_pa", json())).c_str(), fmt(r.value("E_theta_max", json()), "%.1e").c_str(),
                fmt(r.value("strain_min", json())).c_str(), regions.c_str(),
                r.contains("error") ? ("  " + r["error"].get<std::string>()).c_str() : "");
  }
  std::printf("(fr_med, fr_p95: the friction needed, tangential traction / pressure, area-weighted over the pressing\n"
              " vertices off the openings; beyond: their area's share needing more than mu_ref; excess: the area-\n"
              " weighted mean traction beyond mu_ref p, Pa)\nresults: %s\n",
              fs::absolute(args.out).string().c_str());
}

Args parse_args(int argc, char** argv) {
  Args args;
  CLI::App app{"bench_friction: garments solved frictionless and with friction, judged at one reference friction "
               "(docs/performance.md)"};
  app.add_option("--frictions", args.frictions, "the fabric's friction coefficients on skin, one solve each")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--reference", args.reference, "the friction every run's patterns are judged at")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--cases", args.cases, "which garments")->delimiter(',')->check(CLI::IsMember({"sleeve", "liner"}))->capture_default_str();
  app.add_option("--friction-weight", args.friction_weight, "solver.friction_weight")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--friction-margin", args.friction_margin, "solver.friction_margin")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--rest-metric", args.rest_metric, "solver.rest_metric_smoothing for every run (unset: the solver's default)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--time-limit", args.time_limit, "CPU seconds per solve")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--out", args.out, "the JSON results")->capture_default_str();
  app.add_option("--scenes", args.scenes, "the folder of the scenes")->capture_default_str();
  bench::parse_or_exit(app, argc, argv);
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  json results = {{"benchmark", "friction: the balance held by the fabric's friction on skin"},
                  {"versions", library_versions()},
                  {"machine", bench::machine_info()},
                  {"settings", {{"frictions", args.frictions}, {"reference", args.reference}, {"cases", args.cases},
                                {"friction_weight", args.friction_weight}, {"friction_margin", args.friction_margin},
                                {"rest_metric_smoothing", args.rest_metric ? json(*args.rest_metric) : json(nullptr)},
                                {"time_limit_seconds", args.time_limit}}},
                  {"cases", json::array()},
                  {"runs", json::array()}};
  auto save = [&] { bench::write_json_or_exit("bench_friction", args.out, results); };
  try {
    std::vector<Case> cases;
    for (const auto& name : args.cases) {
      if (name == "sleeve") cases.push_back(tapered_sleeve());
      if (name == "liner") {
        std::cerr << "liner: preparing\n";
        for (Case& c : graduated_liners(args)) cases.push_back(std::move(c));
      }
    }
    for (const Case& c : cases) {
      json entry = {{"case", c.name}};
      if (!c.skipped.empty()) {
        entry["skipped"] = c.skipped;
        std::cerr << c.skipped << "\n";
        results["cases"].push_back(entry);
        continue;
      }
      entry["source"] = c.source;
      results["cases"].push_back(entry);
      for (double mu : args.frictions) {
        std::cerr << c.name << " friction " << mu << "\n";
        json row;
        try {
          row = run(c, mu, args);
        } catch (const Error& e) {
          row = {{"error", bench::error_text(e)}};
        }
        row["case"] = c.name;
        row["friction"] = mu;
        results["runs"].push_back(row);
        save();
      }
    }
  } catch (const Error& e) {
    save();
    std::cerr << "bench_friction: " << to_string(e.code()) << ": " << e.message() << "\n  " << e.hint() << "\n";
    return 1;
  }
  save();
  print_table(results, args);
  return 0;
}

// `pattern run SCENE` and `pattern validate SCENE`.
#include <unistd.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "pattern/pipeline/pipeline.h"

namespace pattern::tool {
namespace {

struct RunArgs {
  std::string scene;
  std::string output;
  std::vector<std::string> only, skip;
  bool quiet = false;
  bool json = false;
};

std::vector<std::string> split_commas(const std::vector<std::string>& values) {
  std::vector<std::string> out;
  for (const auto& value : values) {
    size_t start = 0;
    while (start <= value.size()) {
      const size_t comma = std::min(value.find(',', start), value.size());
      if (comma > start) out.push_back(value.substr(start, comma - start));
      start = comma + 1;
    }
  }
  return out;
}

RunOptions run_options(const RunArgs& args) {
  RunOptions options;
  if (!args.output.empty()) options.output = std::filesystem::absolute(args.output);
  options.only = split_commas(args.only);
  options.skip = split_commas(args.skip);
  return options;
}

void add_common(CLI::App* cmd, RunArgs& args) {
  cmd->add_option("scene", args.scene, "scene file (JSON, see docs/scene.md)")->required();
  // One value per occurrence, so that a stage list never swallows the scene; commas split.
  cmd->add_option("--only", args.only, "run only this stage and the stages it needs (repeatable, or a,b)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--skip", args.skip, "never run this stage (repeatable, or a,b)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void print_plan(const Plan& plan) {
  for (const auto& p : plan.stages)
    std::cout << "  " << std::left << std::setw(18) << p.stage->info().name << (p.runs ? "runs" : "skipped: " + p.reason) << "\n";
}

// A pressure map's summary (report: pressure_map) in one line.
std::string pressure_line(const nlohmann::json& m) {
  std::ostringstream text;
  text << std::setprecision(3) << "pressure median " << m["median_pa"].get<double>() << " Pa ("
       << m["median_mmhg"].get<double>() << " mmHg), 90 % of the area " << m["p05_pa"].get<double>() << " to "
       << m["p95_pa"].get<double>() << " Pa";
  if (const double lifting = m["negative_area_fraction"].get<double>(); lifting > 0)
    text << ", " << 100.0 * lifting << " % pulling away";
  return text.str();
}

void print_summary(const RunResult& result) {
  const auto& report = result.report;
  std::cout << "stages:\n";
  for (const auto& s : report.stages) {
    std::cout << "  " << std::left << std::setw(18) << s.name;
    if (s.status == StageStatus::ran)
      std::cout << std::fixed << std::setprecision(3) << s.seconds << " s";
    else
      std::cout << "skipped: " << s.reason;
    if (s.pass > 1) std::cout << " (again: " << s.again_because << ")";
    std::cout << "\n";
    // Whether the solve started from strains (a second pass, solver.start_from), and whose.
    const auto& f = s.figures;
    if (s.name == "solve.relax" && f.is_object() && f.contains("start") && f["start"] == "piece_strains") {
      std::cout << "    started from ";
      if (f.contains("pieces_started_from_files") && f["pieces_started_from_files"].is_number())
        std::cout << "the earlier run's strains (" << f["pieces_started_from_files"] << " pieces, ";
      else
        std::cout << "the first solve's strains (";
      std::cout << f["bars_started_from_strains"] << " bars)\n";
    }
    // The garment's pressure map, every piece at once (io.export's figures).
    if (s.name == "io.export" && f.is_object() && f.contains("pressure_map") && f["pressure_map"].contains("median_pa"))
      std::cout << "    " << pressure_line(f["pressure_map"]) << " (the whole garment)\n";
    // The friction the skin must supply where the balance is not met (report: friction_needed).
    if (s.name == "io.export" && f.is_object() && f.contains("friction_needed") && f["friction_needed"].contains("median")) {
      const auto& fr = f["friction_needed"];
      std::ostringstream line;
      line << std::setprecision(3) << "friction needed (tangential traction / pressure): median " << fr["median"].get<double>()
           << ", 95 % of the pressing area below " << fr["p95"].get<double>();
      if (fr.contains("beyond_friction_area_fraction"))
        line << "; " << 100.0 * fr["beyond_friction_area_fraction"].get<double>() << " % of it needs more than the fabric's "
             << fr["friction"].get<double>();
      line << " (the whole garment)";
      std::cout << "    " << line.str() << "\n";
    }
    // Each pressure region: the mean asked, and what the patterns give there.
    if (s.name == "io.export" && f.is_object() && f.contains("pressure_regions"))
      for (const auto& r : f["pressure_regions"]) {
        std::ostringstream line;
        line << std::setprecision(4) << "region " << r["name"].get<std::string>() << ": asked a mean of "
             << r["asked_pa"].get<double>() << " Pa";
        if (r.contains("mean_pa"))
          line << ", the patterns give " << r["mean_pa"].get<double>() << " Pa; " << pressure_line(r);
        else
          line << ", no pressure defined there";
        std::cout << "    " << line.str() << "\n";
      }
    for (const auto& w : s.warnings) std::cout << "    warning: " << w << "\n";
  }
  std::cout << "pieces:\n";
  for (const auto& [name, piece] : report.pieces.items()) {
    std::cout << "  " << name;
    if (piece.contains("import")) {
      const auto& im = piece["import"];
      // The imported mesh; remeshing and cutting change it, so the solve says how many bars it had.
      if (im.contains("vertices")) std::cout << ": imported " << im["vertices"] << " vertices, " << im["faces"] << " faces";
    }
    if (piece.contains("split_from"))
      std::cout << ": a part of " << piece["split_from"].get<std::string>() << ", split where its lengths lay out on themselves";
    if (piece.contains("merged_into")) std::cout << "; too small, joined to " << piece["merged_into"].get<std::string>();
    if (piece.contains("solve")) {
      const auto& s = piece["solve"];
      if (s.contains("converged"))
        std::cout << "; solve "
                  << (s["converged"].get<bool>()                        ? "converged"
                      : s.contains("stalled") && s["stalled"].get<bool>() ? "stalled (flat, not optimal)"
                                                                          : "did NOT converge");
      if (s.contains("iterations")) std::cout << " in " << s["iterations"] << " iterations";
      if (s.contains("bars")) std::cout << " over " << s["bars"] << " bars";
      if (s.contains("strain_min"))
        std::cout << "; strain min " << s["strain_min"].get<double>() << " mean " << s["strain_mean"].get<double>()
                  << " max " << s["strain_max"].get<double>();
    }
    // What the body feels under the pattern as cut, off the openings (report: pattern.pressure_map).
    if (piece.contains("pattern") && piece["pattern"].contains("pressure_map") &&
        piece["pattern"]["pressure_map"].contains("median_pa"))
      std::cout << "; " << pressure_line(piece["pattern"]["pressure_map"]);
    if (piece.contains("split")) {
      const auto& into = piece["split"]["into"];
      std::cout << "; split into " << into[0].get<std::string>() << " and " << into[1].get<std::string>();
      if (piece["split"].contains("merged"))
        std::cout << ", " << piece["split"]["merged"]["part"].get<std::string>() << " then joined to "
                  << piece["split"]["merged"]["into"].get<std::string>();
      if (piece["split"].value("solved_again", false)) std::cout << ", solved again with the new seam";
    }
    std::cout << "\n";
  }
  std::cout << "output: " << result.output.string() << "\n";
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "run a scene: import, (remesh, cut, sew,) solve, flatten, export");
  add_common(cmd, *args);
  cmd->add_option("-o,--output", args->output, "output folder (default: the scene's \"output\")");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  cmd->add_flag("--json", args->json, "print report.json to stdout instead of the summary");
  cmd->callback([args] {
    const Scene scene = load_scene(args->scene);
    RunOptions options = run_options(*args);
    if (!args->quiet && isatty(2))
      options.progress = [](std::string_view stage, double fraction, std::string_view message) {
        std::cerr << "\r" << stage << " " << static_cast<int>(100 * fraction) << "% " << message << "\033[K" << std::flush;
        if (fraction >= 1.0) std::cerr << "\r\033[K" << std::flush;
      };
    const RunResult result = run_scene(builtin_registry(), scene, options);
    if (args->json)
      std::cout << result.report.to_json().dump(2) << "\n";
    else
      print_summary(result);
    exit_status = 0;
  });
}

void add_validate_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("validate", "check a scene and show the plan, without running anything");
  add_common(cmd, *args);
  cmd->callback([args] {
    const Scene scene = load_scene(args->scene);
    const Plan plan = plan_run(builtin_registry(), scene, run_options(*args));
    std::cout << args->scene << ": valid scene, " << scene.pieces.size() << " piece(s); plan:\n";
    print_plan(plan);
    exit_status = 0;
  });
}

}  // namespace pattern::tool

// `pattern calibrate`: fit the membrane stiffness (or the paper's s) to measured cylinder rows
// (radius mm, pressure Pa, strain) and print the fitted value and every row's residual.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "pattern/error.h"
#include "pattern/solve/calibrate.h"
#include "print_error.h"

namespace pattern::tool {
namespace {

struct CalibrateArgs {
  std::vector<std::string> rows;
  bool paper_table = false;
  std::string model = "membrane";
  double edge_length = 8.0;
};

CalibrationRow parse_row(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw Error(ErrorCode::bad_usage, "calibrate: '" + text + "' is not a row of three numbers",
                  "give --row radius_mm,pressure_pa,strain, e.g. --row 64.75,50,0.3225");
    }
  }
  if (v.size() != 3)
    throw Error(ErrorCode::bad_usage, "calibrate: '" + text + "' has " + std::to_string(v.size()) + " values, not 3",
                "give --row radius_mm,pressure_pa,strain, e.g. --row 64.75,50,0.3225");
  return {v[0], v[1], v[2]};
}

int run(const CalibrateArgs& args) {
  std::vector<CalibrationRow> rows;
  if (args.paper_table) rows = paper_fea_table();
  for (const auto& r : args.rows) rows.push_back(parse_row(r));
  if (rows.empty())
    throw Error(ErrorCode::bad_usage, "calibrate: no rows given",
                "give --row radius_mm,pressure_pa,strain (repeatable) or --paper-table");
  const bool paper = args.model == "paper";
  const CalibrationResult fit = paper ? calibrate_paper_s(rows, args.edge_length) : calibrate_membrane_stiffness(rows);
  char line[256];
  if (paper)
    std::snprintf(line, sizeof line, "paper s: %.6g (eq. 5 on a cylinder at %.6g mm edges; fitted to %zu rows)\n",
                  fit.value, args.edge_length, rows.size());
  else
    std::snprintf(line, sizeof line, "membrane stiffness: %.6g N/m (fitted to %zu rows)\n", fit.value, rows.size());
  std::cout << line;
  std::cout << "radius_mm  pressure_pa  strain    predicted  residual\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    std::snprintf(line, sizeof line, "%9.4g  %11.4g  %8.5g  %9.5g  %+7.3f%%\n", rows[i].radius, rows[i].pressure,
                  rows[i].strain, fit.predicted_strain[i], 100.0 * fit.relative_residual[i]);
    std::cout << line;
  }
  std::snprintf(line, sizeof line, "largest residual: %.3f%%\n", 100.0 * fit.max_relative_residual);
  std::cout << line;
  return 0;
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  auto* cmd = app.add_subcommand(
      "calibrate", "fit the membrane stiffness (or the paper's s) to measured rows: radius mm, pressure Pa, strain");
  cmd->add_option("--row", args->rows, "a measured row radius_mm,pressure_pa,strain (repeatable)");
  cmd->add_flag("--paper-table", args->paper_table, "use the six rows of the paper's FEA table (Table 2)");
  cmd->add_option("--model", args->model, "what to fit: membrane (stiffness, N/m) or paper (s of eq. 5)")
      ->check(CLI::IsMember({"membrane", "paper"}));
  cmd->add_option("--edge-length", args->edge_length, "paper model: the mesh edge length s is fitted for, mm")
      ->check(CLI::PositiveNumber);
  cmd->callback([args] {
    try {
      exit_status = run(*args);
    } catch (const Error& e) {
      print_error(e);
      exit_status = pattern::exit_status(e.code());
    }
  });
}

}  // namespace pattern::tool

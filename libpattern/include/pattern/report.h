// What a run did, written as DIR/report.json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pattern {

enum class StageStatus { ran, skipped };
std::string_view to_string(StageStatus status);

struct StageRecord {
  std::string name;
  StageStatus status = StageStatus::skipped;
  std::string reason;  // why it was skipped; empty when it ran
  int pass = 1;        // 2 where a later stage had it run again (StageContext::run_again_from)
  std::string again_because;  // on the second pass: why it runs again
  double seconds = 0.0;
  nlohmann::json figures = nlohmann::json::object();  // the stage's own numbers
  std::vector<std::string> warnings;
};

struct RunReport {
  std::string scene;  // the scene file
  std::vector<StageRecord> stages;
  // Per piece, keyed by piece name: metrics, iterations, convergence, strain statistics, ...
  // Each stage writes under its own key, e.g. pieces["sleeve"]["solve"].
  nlohmann::json pieces = nlohmann::json::object();
  nlohmann::json versions = nlohmann::json::object();  // library and dependency versions
  std::string solver_backend;  // which sparse Cholesky ran, e.g. "CHOLMOD supernodal (AMD)"

  nlohmann::json to_json() const;
};

// Versions of libpattern and of the libraries it was built against.
nlohmann::json library_versions();

}  // namespace pattern

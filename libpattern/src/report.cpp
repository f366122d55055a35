#include "pattern/report.h"

#include <CGAL/version.h>
#include <Eigen/Core>
#include <assimp/version.h>
#include <cholmod.h>

namespace pattern {

std::string_view to_string(StageStatus status) {
  switch (status) {
    case StageStatus::ran: return "ran";
    case StageStatus::skipped: return "skipped";
  }
  return "?";
}

nlohmann::json RunReport::to_json() const {
  nlohmann::json out;
  out["scene"] = scene;
  out["versions"] = versions;
  out["solver_backend"] = solver_backend;
  out["stages"] = nlohmann::json::array();
  for (const auto& s : stages) {
    nlohmann::json j;
    j["name"] = s.name;
    j["status"] = to_string(s.status);
    if (!s.reason.empty()) j["reason"] = s.reason;
    if (s.pass > 1) {
      j["pass"] = s.pass;
      j["again_because"] = s.again_because;
    }
    j["seconds"] = s.seconds;
    if (!s.figures.empty()) j["figures"] = s.figures;
    if (!s.warnings.empty()) j["warnings"] = s.warnings;
    out["stages"].push_back(std::move(j));
  }
  out["pieces"] = pieces;
  return out;
}

nlohmann::json library_versions() {
  return {
      {"libpattern", PATTERN_VERSION},
      {"cgal", CGAL_VERSION_STR},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                    std::to_string(EIGEN_MINOR_VERSION)},
      {"assimp", std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) + "." +
                     std::to_string(aiGetVersionPatch())},
      {"cholmod", std::to_string(CHOLMOD_MAIN_VERSION) + "." + std::to_string(CHOLMOD_SUB_VERSION) + "." +
                      std::to_string(CHOLMOD_SUBSUB_VERSION)},
  };
}

}  // namespace pattern

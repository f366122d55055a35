// Planning and running a scene: order the stages, skip what the scene does not need (and say
// why), check that every stage's needs are met before anything runs, then run.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pattern/io/scene.h"
#include "pattern/pipeline/registry.h"
#include "pattern/report.h"
#include "pattern/stage.h"

namespace pattern {

struct RunOptions {
  std::optional<std::filesystem::path> output;  // overrides the scene's "output"
  std::vector<std::string> only;  // run these stages and the stages they need
  std::vector<std::string> skip;  // never run these
  ProgressFn progress;
};

struct PlannedStage {
  const Stage* stage = nullptr;
  bool runs = false;
  std::string reason;  // why it is skipped
  Options options;
};

struct Plan {
  std::vector<PlannedStage> stages;
};

// Throws Error(bad_usage) for an unknown stage name in only/skip, Error(bad_scene) for a bad
// stage section or for a stage whose needs no running stage provides.
Plan plan_run(const Registry& registry, const Scene& scene, const RunOptions& options);

// Runs the plan's stages in order on `garment`, recording each (ran, or skipped and why) in
// `report.stages`. A stage may ask to run again from an earlier stage that runs
// (StageContext::run_again_from): once per run, the stages from there to it run again, with
// pass 2, and are recorded again (the plan's skipped stages in between are not); a request
// not granted is a warning on the asking stage's record. Errors are rethrown with the stage's
// name in front; out of memory and other exceptions become Errors. Writes nothing but what the
// stages write into `output`.
void run_planned_stages(const Plan& plan, const Scene& scene, Garment& garment, OutputDir& output, RunReport& report,
                        const ProgressFn& progress = {});

struct RunResult {
  RunReport report;
  std::filesystem::path output;  // the committed output folder
};

// Plans, runs every planned stage, writes report.json and commits the output folder.
// On any Error, the temporary folder is removed and the error is rethrown with the stage's
// name in front.
RunResult run_scene(const Registry& registry, const Scene& scene, const RunOptions& options);

}  // namespace pattern

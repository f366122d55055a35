// A scene's garment as the solver would get it, for the benchmarks that start from the
// project's scenes: the stages `last` names and those they need (io.import, mesh.validate,
// seams.cut, mesh.remesh), planned and run as `pattern run --only <last>` would.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bench_clock.h"
#include "pattern/error.h"
#include "pattern/garment.h"
#include "pattern/io/output_dir.h"
#include "pattern/io/scene.h"
#include "pattern/pipeline/pipeline.h"
#include "pattern/pipeline/registry.h"
#include "pattern/report.h"

namespace pattern::bench {

struct SceneGarment {
  Garment garment;
  std::string source;   // the scene and the stages that ran
  std::string skipped;  // why it cannot run (a missing mesh); empty when it can
  double seconds = 0;
};

// `scratch` is the folder the stages may stage files in; it is never committed.
inline SceneGarment scene_garment(const std::filesystem::path& file, const std::filesystem::path& scratch,
                                  const std::vector<std::string>& last) {
  SceneGarment c;
  Scene scene = load_scene(file);
  const std::string name = file.stem().string();
  for (const PieceSpec& spec : scene.pieces)
    if (!std::filesystem::exists(spec.mesh)) {
      c.skipped = spec.mesh.string() + " is missing (the shared meshes, ../shared/meshes/SOURCES.md); " + name + " was not run";
      return c;
    }
  const double start = now_seconds();
  scene.output = scratch;
  RunOptions run;
  run.only = last;
  const Plan plan = plan_run(builtin_registry(), scene, run);
  OutputDir output(scene.output);
  c.garment.material = scene.material;
  RunReport report;
  try {
    run_planned_stages(plan, scene, c.garment, output, report);
  } catch (const Error& e) {
    throw e.with_context(name + ".json");
  }
  std::string ran;
  for (const StageRecord& record : report.stages)
    if (record.status == StageStatus::ran) ran += (ran.empty() ? "" : ", ") + record.name;
  c.source = "meshes/scenes/" + name + ".json through " + ran;
  c.seconds = now_seconds() - start;
  return c;
}

}  // namespace pattern::bench

// baseline.arap: CGAL's ARAP parameterisation (flatten/arap.h), for comparison.
#include "pattern/flatten/arap.h"
#include "pattern/flatten/from_lengths.h"
#include "stages/baseline_stage.h"

namespace pattern::stages {

std::unique_ptr<Stage> make_baseline_arap_stage() {
  return std::make_unique<BaselineStage>(
      baseline_info("baseline.arap", "CGAL as-rigid-as-possible parameterisation, for comparison", ""), "arap",
      [](const Piece& piece, const Options&, const Scene& scene) {
        BaselineResult result = arap_layout(piece.mesh, piece.topology, {}, piece.name);
        make_upright(piece.mesh, result.positions, scene.up);  // as ours: rigid, so the figures move by rounding only
        return result;
      });
}

}  // namespace pattern::stages

// baseline.lscm: CGAL's LSCM with CHOLMOD (flatten/lscm.h), for comparison.
#include "pattern/flatten/from_lengths.h"
#include "pattern/flatten/lscm.h"
#include "stages/baseline_stage.h"

namespace pattern::stages {

std::unique_ptr<Stage> make_baseline_lscm_stage() {
  return std::make_unique<BaselineStage>(
      baseline_info("baseline.lscm", "CGAL least-squares conformal map, for comparison", ""), "lscm",
      [](const Piece& piece, const Options&, const Scene& scene) {
        BaselineResult result = lscm_layout(piece.mesh, piece.topology, {}, piece.name);
        make_upright(piece.mesh, result.positions, scene.up);  // as ours: rigid, so the figures move by rounding only
        return result;
      });
}

}  // namespace pattern::stages

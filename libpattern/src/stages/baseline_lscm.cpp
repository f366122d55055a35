// baseline.lscm: CGAL's LSCM with CHOLMOD (flatten/lscm.h), for comparison.
#include "pattern/flatten/lscm.h"
#include "stages/baseline_stage.h"

namespace pattern::stages {

std::unique_ptr<Stage> make_baseline_lscm_stage() {
  return std::make_unique<BaselineStage>(
      baseline_info("baseline.lscm", "CGAL least-squares conformal map, for comparison", ""), "lscm",
      [](const Piece& piece, const Options&, const Scene&) { return lscm_layout(piece.mesh, piece.topology, {}, piece.name); });
}

}  // namespace pattern::stages

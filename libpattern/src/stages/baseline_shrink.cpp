// baseline.shrink: a geometric flattening shrunk by a fixed reduction (flatten/shrink.h).
#include "pattern/flatten/shrink.h"
#include "stages/baseline_stage.h"

namespace pattern::stages {

std::unique_ptr<Stage> make_baseline_shrink_stage() {
  StageInfo info = baseline_info("baseline.shrink", "a geometric flattening shrunk by a fixed reduction: the industry habit",
                                 "shrink");
  info.options = {{"reduction", OptionType::number, 0.10, 0.0, 0.95, {}, "",
                   "fraction removed from every length of the geometric flattening (0.1 = 10%)"}};
  return std::make_unique<BaselineStage>(std::move(info), "shrink", [](const Piece& piece, const Options& options, const Scene& scene) {
    ShrinkOptions shrink;
    shrink.reduction = options.number("reduction");
    shrink.flatten.up = scene.up;
    return shrink_layout(piece.mesh, piece.topology, shrink, piece.name);
  });
}

}  // namespace pattern::stages

#include "pattern/flatten/shrink.h"

#include <chrono>

#include "pattern/error.h"
#include "pattern/mesh/geometry.h"

namespace pattern {

BaselineResult shrink_layout(const TriangleMesh& mesh, const Topology& topo, const ShrinkOptions& options,
                             const std::string& what) {
  if (!(options.reduction >= 0.0 && options.reduction < 1.0))
    throw Error(ErrorCode::bad_scene, what + ": shrink reduction " + std::to_string(options.reduction) + " is outside [0, 1)",
                "give the fraction to remove from every length, e.g. 0.1 for 10%");
  const auto start = std::chrono::steady_clock::now();
  const FlattenResult geometric = flatten_from_lengths(mesh, topo, edge_lengths(mesh, topo), options.flatten);
  BaselineResult result;
  result.method = "shrink";
  result.positions = geometric.positions;
  result.scale = 1.0 - options.reduction;
  for (auto& p : result.positions) p *= result.scale;
  move_to_origin(mesh, result.positions);
  result.iterations = geometric.refine.iterations;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace pattern

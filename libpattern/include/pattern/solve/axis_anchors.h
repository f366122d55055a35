// Pressure anchors spread along a piece, as the benchmark (bench_acceptance) and the tests
// that reproduce its cases place them: like the paper's Fig. 6, 1, 3 or 4 anchors along the
// long axis of the garment's largest piece, each asking about what a uniform strain gives there.
#pragma once

#include <vector>

#include "pattern/garment.h"

namespace pattern {

struct AxisAnchor {
  int vertex = -1;
  Vec3 point = Vec3::Zero();
  double pressure = 0;        // Pa, under the model asked for
  double uniform_strain = 0;  // the strain whose pressure it asks
};

struct AxisAnchors {
  int piece = -1;  // the largest piece by faces (the first of those)
  std::vector<AxisAnchor> anchors;
};

// `count` anchors (0 to 4) on the garment's largest piece, at 0.5 (one), 0.3, 0.5, 0.7
// (three), or the first `count` of 0.25, 0.4, 0.55, 0.7 of the extent of its bounding box's
// longest axis: each at the interior vertex nearest that level on the high side of the next
// axis (distance along the axis times 10 minus the coordinate on the next axis, smallest
// wins), among those where both pressure models give a positive pressure, each vertex once.
// Anchor i asks the pressure that a uniform strain of 0.10, 0.15, 0.08 or 0.12 (times
// `strain_scale`) gives there under `model`, with the garment's material. Throws
// Error(bad_mesh) where no vertex qualifies, Error(bad_usage) for a count outside 0 to 4 or a
// scale that is not positive.
AxisAnchors axis_anchors(const Garment& garment, int count, PressureModel model, double strain_scale = 1.0);

// The same, added to the piece as pressure anchors.
AxisAnchors add_axis_anchors(Garment& garment, int count, PressureModel model, double strain_scale = 1.0);

}  // namespace pattern

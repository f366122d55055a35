// The whole flattening of one piece from its relaxed lengths (paper, section 4.2): the
// angle-based least-squares layout, its Gauss-Newton refinement, and the validity checks.
#pragma once

#include <vector>

#include "pattern/flatten/layout_from_lengths.h"
#include "pattern/flatten/overlap_cut.h"
#include "pattern/flatten/pattern_validity.h"
#include "pattern/flatten/refine.h"

namespace pattern {

struct FlattenOptions {
  LayoutOptions layout;
  RefineOptions refine;
  bool refine_enabled = true;  // false: keep the least-squares layout as it is
  // Turn the finished pattern (a rigid motion, which changes no length) so that `up` on the
  // body is up (+y) on the pattern, and move its box to start at (0, 0): a cutter reads it the
  // way it is worn. Pieces with no height (flat across `up`) are only moved.
  bool upright = true;
  Vec3 up = Vec3::UnitZ();  // unit length; the scene's "up"
  // Where the least-squares layout folds over (flipped triangles or a self-overlapping
  // boundary), start the refinement from Tutte's embedding instead, which cannot fold, so the
  // pattern comes out valid. Only for a piece that is one disk.
  bool tutte_fallback = true;
  // Where the pattern of a disk misses its lengths (E_L > 1e-9) because their layout, exact to
  // them (E_L <= 1e-9), crosses its own boundary, look for a cut that separates the parts lying
  // on each other (overlap_cut.h).
  bool propose_cut = true;
};

struct FlattenResult {
  std::vector<Vec2> positions;  // #V, mm, the pattern
  LayoutResult layout;          // the first layout (its positions are kept)
  bool started_from_tutte = false;  // the refinement started from Tutte's embedding
  RefineResult refine;          // empty (iterations 0) when refinement is disabled
  PatternValidity validity;     // of `positions`
  double length_error = 0.0;    // E_L of `positions`
  // Where the pattern misses its lengths and the first layout, exact to them, crosses its own
  // boundary: a cut that would separate the overlapping parts (its path is empty where none
  // was looked for or found).
  OverlapCut overlap_cut;
};

// Rotates `flat` about the origin so that the least-squares gradient of the height up . p over the
// layout points along +y, then moves the box of the used vertices to start at (0, 0).
void make_upright(const TriangleMesh& mesh, std::vector<Vec2>& flat, const Vec3& up = Vec3::UnitZ());

FlattenResult flatten_from_lengths(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                                   const FlattenOptions& options = {});

}  // namespace pattern

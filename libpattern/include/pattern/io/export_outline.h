// What a cutter needs drawn for one piece, in pattern coordinates (mm), computed once and drawn
// by both the SVG and the DXF writers: the sew line (the boundary), the cut line (the boundary
// offset outward by the seam allowance), the sewn runs labelled with their seam, notches at
// matching points of both sides of every seam, and the piece's name.
#pragma once

#include <string>
#include <vector>

#include "pattern/garment.h"

namespace pattern {

struct OutlineOptions {
  double seam_allowance = 0.0;  // mm, outward offset of the cut line; 0 = cut on the sew line
  double notch_spacing = 50.0;  // mm of 3D seam length between notches (plus one at each end)
  double notch_length = 5.0;    // mm, drawn inward from the sew line
};

struct Polyline2 {
  std::vector<Vec2> points;
  bool closed = false;
};

struct SeamRun {
  std::string seam;              // the seam's name
  std::string label;             // what is written beside it: the seam and the piece it sews to
  std::vector<Vec2> points;      // along the sewn edges
  Vec2 label_at = Vec2::Zero();  // inside the piece, beside the run's middle
  double label_angle = 0.0;      // radians, along the run there
};

struct Notch {
  Vec2 from = Vec2::Zero(), to = Vec2::Zero();  // on the sew line, and notch_length inward
};

struct PatternOutline {
  std::vector<Polyline2> sew_line;  // boundary loops, closed, as topo.boundary_loops
  std::vector<Polyline2> cut_line;  // the same loops offset outward by the allowance
  std::vector<SeamRun> seams;
  std::vector<Notch> notches;
  Vec2 name_at = Vec2::Zero();  // area centroid of the pattern
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  // bounding box of the cut line
};

// `flat` is #V for garment.pieces[piece]. Seams come from garment.seams.
// The height (mm) of a text of `text` centred at the outline's name_at: 8 mm, less where the
// piece is too small for it (a glyph is about 0.6 of the height wide; the split-off flap of the
// tights is 29 by 16 mm), 2 mm at least.
double name_height(const PatternOutline& outline, const std::string& text);

PatternOutline pattern_outline(const Garment& garment, int piece, const std::vector<Vec2>& flat,
                               const OutlineOptions& options = {});

}  // namespace pattern

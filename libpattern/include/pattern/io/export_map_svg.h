// The garment as worn, drawn from four sides in one SVG, its faces coloured by a per-vertex
// quantity (the pressure map, the strain): a 3D map that opens in any browser, where strain.ply
// and pressure.ply need a mesh viewer.
//
// The views look at the garment horizontally, `up` up on the page, from four directions 90
// degrees apart around `up`; the first is the coordinate axis least aligned with `up` (z, then
// x, then y, on a tie: MakeHuman's front, +z, for "up": "+y"). Faces are drawn far to near
// (the painter's algorithm, by their centroids' depth), so a face hides what lies behind it.
// Views are scaled alike, to `view_height` mm for the garment's height; the picture is not to
// scale, and its coordinates have 3 decimals (the cut files keep 17 significant digits).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pattern/garment.h"

namespace pattern {

// A point to mark on the map (an anchor): a ring drawn over the faces in every view its
// surface faces (normal . view direction > 0.2), with `label` as its tooltip. A ring facing the
// viewer can still be behind another part of the garment (an arm before the torso).
struct MapMarker {
  Vec3 position;
  Vec3 normal;  // unit, outward
  std::string label;
};

// A line to draw over the faces (a pressure region's edge): 3D segments, each drawn in the views
// its face faces (normal . view direction > 0), dashed, with `label` as its tooltip.
struct MapOutline {
  struct Segment {
    Vec3 a, b;
    Vec3 normal;  // unit, outward: the face's it crosses
  };
  std::vector<Segment> segments;
  std::string label;
};

// The segments where `values` (#V, one per vertex of `mesh`) crosses `level` inside the faces of
// `mesh`: a face whose corners lie on both sides gets the segment between the two points on its
// edges where the linear interpolation meets the level (a corner exactly at the level counts
// above it, so that no segment is drawn twice).
std::vector<MapOutline::Segment> level_segments(const TriangleMesh& mesh, const std::vector<double>& values, double level);

struct MapSvgOptions {
  Vec3 up = Vec3::UnitZ();  // unit length: the scene's up
  std::string title;        // the picture's title, above the views
  std::string quantity;     // the legend's label, with its unit: "pressure on the body, Pa"
  double lo = 0.0, hi = 0.0;  // the colour ramp's range (blue to red); values outside are clamped
  // A second unit for the legend's numbers: its name and how many of the first make one
  // (mmHg, 133.322 Pa). Empty name: none.
  std::string also_unit;
  double also_per = 1.0;
  int decimals = 1;  // of the legend's numbers
  double view_height = 120.0;  // mm
  std::vector<MapMarker> markers;
  std::vector<MapOutline> outlines;
};

struct MapView {
  Vec3 from;                // unit direction from the garment to the viewer
  std::string name;         // "+z", "-x", or the direction's components where it is no axis
};
// The four views for `up`, in drawing order.
std::vector<MapView> map_views(const Vec3& up);

// values[p]: #V values at garment.pieces[p]'s vertices (nullptr: the piece is not drawn). A
// face is coloured by the mean of its three vertices' values, grey where one is nullopt.
std::string garment_map_svg(const Garment& garment, const std::vector<const std::vector<std::optional<double>>*>& values,
                            const MapSvgOptions& options);

}  // namespace pattern

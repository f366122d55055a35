// SVG drawings of patterns, to scale in mm (1 SVG user unit = 1 mm):
//  - pattern_svg: one piece, faces coloured by strain with a legend, the cut line, sewn edges
//    dashed and labelled with their seam, notches at matching points, and the piece's name;
//  - overlay_svg: several layouts of one piece (ours and the baselines) outlined on one sheet,
//    each rotated and moved onto the first by a least-squares rigid fit, like the paper's
//    Fig. 6(e, f).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pattern/garment.h"
#include "pattern/io/export_outline.h"

namespace pattern {

struct SvgOptions {
  OutlineOptions outline;
  double margin = 10.0;  // mm around the drawing
  // Colour range of the strain map; unset = the strains' own min and max.
  std::optional<double> strain_min, strain_max;
  std::string note;  // a line written under the name (e.g. "geometric pattern: no rest lengths")
};

// `flat` is #V, `strains` is #E (one per bar) for garment.pieces[piece].
std::string pattern_svg(const Garment& garment, int piece, const std::vector<Vec2>& flat,
                        const std::vector<double>& strains, const SvgOptions& options = {});

struct OverlayLayout {
  std::string name;  // "ours", "lscm", ...
  const std::vector<Vec2>* positions = nullptr;
};

// Layouts of garment.pieces[piece]; the first is the reference the others are fitted onto.
std::string overlay_svg(const Garment& garment, int piece, const std::vector<OverlayLayout>& layouts,
                        double margin = 10.0);

// The rigid motion (rotation and translation, no reflection) that best maps `moving` onto
// `reference` in least squares over the vertices used by `mesh`'s faces, applied to `moving`.
std::vector<Vec2> fit_rigidly(const TriangleMesh& mesh, const std::vector<Vec2>& reference, const std::vector<Vec2>& moving);

// Escapes &, <, >, " and ' for XML text and attributes.
std::string xml_escape(const std::string& text);

}  // namespace pattern

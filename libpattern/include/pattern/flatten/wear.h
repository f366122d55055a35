// What a flat layout gives when it is worn on the piece's 3D mesh: strain per bar = 3D length /
// flat length - 1, and the pressure at the anchors under the garment's pressure model
// (solve/pressure.h). This is how our pattern and the baselines are compared.
//
// At an anchor on a seam the body feels the bars of every vertex sewn there, which the solve
// balances as one node (the paper's eq. 6). garment_wear_figures takes that pressure from all
// the pieces' layouts at once; wear_figures, which sees one piece, counts that piece's bars.
#pragma once

#include <optional>
#include <vector>

#include "pattern/flatten/pattern_metrics.h"
#include "pattern/flatten/pattern_validity.h"
#include "pattern/garment.h"

namespace pattern {

struct AnchorPressure {
  int vertex = -1;
  double target = 0.0;                 // Pa
  // Pa; nullopt where the model is undefined (eq. 5 on flat parts), or where a piece sewn to the
  // anchor's vertex has no layout.
  std::optional<double> pressure;
  int anchor = -1;           // index into the piece's anchors
  int sewn_vertices = 1;     // the vertices whose bars the pressure counts: more than 1 on a seam
};

struct WearFigures {
  std::vector<double> strains;  // #E, 3D length / flat length - 1
  StrainSummary strain;
  // E_L of the layout against the piece's rest lengths, or against its 3D lengths when it has
  // none (then it measures how far the layout is from an isometry).
  double length_error = 0.0;
  bool against_rest_lengths = false;
  PressureModel pressure_model = PressureModel::membrane;  // the material's, which the anchors use
  std::vector<AnchorPressure> anchors;  // the pressure anchors, in the piece's order
  // E_P = (1 / m_a) sum |p_v - p0_v| over the pressure anchors where p is defined (paper eq. 21),
  // Pa; nullopt without such anchors.
  std::optional<double> pressure_error;
  PatternValidity validity;
};

WearFigures wear_figures(const Piece& piece, const Material& material, const std::vector<Vec2>& layout);

// Every piece of the garment worn from its layout, layouts[p] (nullptr: the piece has none, and
// its figures are nullopt). As wear_figures, but the pressure at an anchor on a sewn node sums
// the bars of all the node's vertices, with the node's normal and area, as the solve does
// (RelaxModel::anchors[i].pressure_coeffs).
std::vector<std::optional<WearFigures>> garment_wear_figures(const Garment& garment,
                                                             const std::vector<const std::vector<Vec2>*>& layouts);

}  // namespace pattern

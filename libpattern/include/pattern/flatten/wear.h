// What a flat layout gives when it is worn on the piece's 3D mesh: strain per bar = 3D length /
// flat length - 1, and the pressure at the anchors under the garment's pressure model
// (solve/pressure.h). This is how our pattern and the baselines are compared.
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
  std::optional<double> pressure;      // Pa; nullopt where the model is undefined (eq. 5 on flat parts)
};

struct WearFigures {
  std::vector<double> strains;  // #E, 3D length / flat length - 1
  StrainSummary strain;
  // E_L of the layout against the piece's rest lengths, or against its 3D lengths when it has
  // none (then it measures how far the layout is from an isometry).
  double length_error = 0.0;
  bool against_rest_lengths = false;
  std::vector<AnchorPressure> anchors;  // the pressure anchors, in the piece's order
  // E_P = (1 / m_a) sum |p_v - p0_v| over the pressure anchors where p is defined (paper eq. 21),
  // Pa; nullopt without such anchors.
  std::optional<double> pressure_error;
  PatternValidity validity;
};

WearFigures wear_figures(const Piece& piece, const Material& material, const std::vector<Vec2>& layout);

}  // namespace pattern

// The figures of flat patterns as report JSON: validity, flattening convergence, and what a
// layout gives when worn. Shared by the flatten, baseline and export stages.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "pattern/flatten/from_lengths.h"
#include "pattern/flatten/pattern_metrics.h"
#include "pattern/flatten/pattern_validity.h"

namespace pattern {

nlohmann::json to_json(const PatternValidity& validity);
nlohmann::json to_json(const StrainSummary& summary);
nlohmann::json to_json(const SeamLengthCheck& check);
// The flattening's figures: E_L of the layout and after refinement, iterations, validity.
nlohmann::json to_json(const FlattenResult& result);

}  // namespace pattern

#include "pattern/flatten/wear.h"

namespace pattern {
// A layout's wear figures for the report and the comparison: E_P, strain min/mean/max,
// fraction in compression, E_L, validity, and `seconds` when given (>= 0).
nlohmann::json to_json(const WearFigures& wear, double seconds = -1.0);
// The pressure map's summary, in Pa and mmHg (no min, mean, max where no vertex has a pressure).
nlohmann::json to_json(const PressureMapSummary& summary);
// {vertices, median, p95, max, mean_traction_pa}: the friction needed, tau / p (wear.h).
nlohmann::json to_json(const FrictionSummary& summary);
}  // namespace pattern

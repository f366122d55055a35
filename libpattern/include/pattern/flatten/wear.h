// What a flat layout gives when it is worn on the piece's 3D mesh: strain per bar = 3D length /
// flat length - 1, and the pressure at the anchors under the garment's pressure model
// (solve/pressure.h). This is how our pattern and the baselines are compared.
//
// At an anchor on a seam the body feels the bars of every vertex sewn there, which the solve
// balances as one node (the paper's eq. 6). garment_wear_figures takes that pressure from all
// the pieces' layouts at once; wear_figures, which sees one piece, counts that piece's bars.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "pattern/flatten/pattern_metrics.h"
#include "pattern/flatten/pattern_validity.h"
#include "pattern/garment.h"

namespace pattern {

struct RelaxModel;  // pattern/solve/relax_model.h

struct AnchorPressure {
  int vertex = -1;
  double target = 0.0;                 // Pa
  // Pa; nullopt where the model is undefined (eq. 5 on flat parts), or where a piece sewn to the
  // anchor's vertex has no layout.
  std::optional<double> pressure;
  int anchor = -1;           // index into the piece's anchors
  int sewn_vertices = 1;     // the vertices whose bars the pressure counts: more than 1 on a seam
};

// The pressure map over a piece's vertices off the free boundary (the openings: cuffs, hems),
// where the ring is open and the membrane's normal load is not a pressure the body feels alike.
// Sewn boundary vertices count: on the body they are inside the garment.
struct PressureMapSummary {
  int vertices = 0;        // vertices off the free boundary where the pressure is defined
  int undefined = 0;       // vertices off the free boundary where it is not
  double min = 0.0, max = 0.0;
  double mean = 0.0;       // weighted by the vertices' mixed Voronoi areas
  // Area-weighted quantiles: the pressure below which 5 %, 50 %, 95 % of that area lies (a few
  // vertices at a crotch or a heel set min and max).
  double p05 = 0.0, median = 0.0, p95 = 0.0;
  // The share of that area where the pressure is negative, below -lifting_floor_pa: the
  // fabric bridges a hollow there and pulls away from the body instead of pressing on it.
  double negative_area_fraction = 0.0;
};

// Pa. A pressure above -1e-3 Pa (1 mmHg is 133.322 Pa) does not count as pulling away: an
// isometric layout (LSCM's) presses 0 Pa give or take 1e-9, and half its area would count.
inline constexpr double lifting_floor_pa = 1e-3;

// The summary of `pressures` (#V, Pa) over `piece`'s vertices on no free edge (on no boundary
// edge where the piece has no edge kinds) and with an edge, weighted by `areas` (#V, mm^2; all
// alike where they sum to 0). A vertex without a finite pressure counts as undefined.
PressureMapSummary summarize_pressure_map(const Piece& piece, const std::vector<std::optional<double>>& pressures,
                                          const std::vector<double>& areas);

// The friction the skin must supply under the patterns: at each vertex the tangential traction
// (the tangent components of the bars' net force over the vertex's area, which is the solve's
// equilibrium residual there, Pa) over the pressure. Without friction the balance the solve asks
// is frictionless (tangent force 0); with the material's friction mu it asks |tau| <= mu p
// (friction_cone.h). Either way the garment stays put only where the skin holds |tau| <= mu p. Taken, area-weighted, over the map's vertices that press (p above
// lifting_floor_pa): where the fabric pulls away no friction holds it (negative_area_fraction).
// Membrane model only: eq. 5's balance rows have no unit of pressure.
struct FrictionSummary {
  int vertices = 0;                       // the pressing vertices it is over
  double median = 0.0, p95 = 0.0, max = 0.0;  // of tau / p
  double mean_traction = 0.0;             // Pa, the area-weighted mean of |tau| over them
  double friction = 0.0;                  // the material's coefficient, mu
  // With friction: the share of their area that needs more than mu (where the garment slips),
  // and the area-weighted mean of the traction beyond mu p, Pa.
  std::optional<double> beyond_friction;
  std::optional<double> mean_excess;
};

struct WearFigures;
// Per vertex of the piece, tau / p where friction_needed counts it (off the openings, pressing
// above lifting_floor_pa, traction finite), nothing elsewhere; empty without tractions.
std::vector<std::optional<double>> friction_needed_at_vertices(const Piece& piece, const WearFigures& w);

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
  // #V, Pa: the pressure the body feels at every vertex under the pressure model, the anchors'
  // formula applied everywhere (the pressure map). nullopt where the model is undefined (eq. 5
  // on flat parts), at a vertex without area, or at a sewn vertex where a piece sewn there has
  // no layout.
  std::vector<std::optional<double>> vertex_pressures;
  std::vector<double> vertex_areas;  // #V, mm^2: the mixed Voronoi areas the map is weighted by
  PressureMapSummary pressure_map;
  // #V, Pa: the tangential traction at every vertex (FrictionSummary), a sewn vertex its node's;
  // filled by garment_wear_figures under the membrane model (empty otherwise), nullopt where
  // the pressure is.
  std::vector<std::optional<double>> vertex_tractions;
  FrictionSummary friction;
  PatternValidity validity;
};

WearFigures wear_figures(const Piece& piece, const Material& material, const std::vector<Vec2>& layout);

// Every piece of the garment worn from its layout, layouts[p] (nullptr: the piece has none, and
// its figures are nullopt). As wear_figures, but the pressure at an anchor on a sewn node sums
// the bars of all the node's vertices, with the node's normal and area, as the solve does
// (RelaxModel::anchors[i].pressure_coeffs), and so does the pressure map at every sewn vertex
// (RelaxModel::node_pressure_coeffs): every vertex of a node has the node's pressure.
std::vector<std::optional<WearFigures>> garment_wear_figures(const Garment& garment,
                                                             const std::vector<const std::vector<Vec2>*>& layouts);

// The solver's model of `garment` (RelaxModelOptions::node_pressures) that garment_wear_figures
// takes the sewn nodes' pressures and every node's traction from: built once, it serves every
// layout of the same garment (ours and each baseline's). Null where the garment needs none
// (no vertex sewn to another, and not the membrane model) or where it cannot be built (a stale
// topology, an unsnapped anchor: nothing the pipeline hands over), and then those vertices stay
// unknown rather than one-sided.
std::unique_ptr<RelaxModel> wear_model(const Garment& garment);

// As above, with the model wear_model built for `garment` (nullptr: none). Throws
// Error(internal) for a model of another garment.
std::vector<std::optional<WearFigures>> garment_wear_figures(const Garment& garment,
                                                             const std::vector<const std::vector<Vec2>*>& layouts,
                                                             const RelaxModel* model);

// The pressure map's summary over every piece with figures at once (the vertices of a sewn node
// count once per piece, each with its own area): the garment's median and quantiles, where the
// pieces' own would let the most extreme piece speak for all.
PressureMapSummary summarize_garment_pressure_map(const Garment& garment,
                                                  const std::vector<std::optional<WearFigures>>& wear);

// The friction summary over every piece with figures at once, as summarize_garment_pressure_map.
FrictionSummary summarize_garment_friction(const Garment& garment, const std::vector<std::optional<WearFigures>>& wear);

// The map's summary over the vertices a pressure region holds (region_vertices), every piece
// at once as summarize_garment_pressure_map: its `mean` is the area-weighted mean pressure the
// region asks of the solve, measured on the patterns as cut. A region's vertex on a piece
// without figures counts as undefined.
PressureMapSummary summarize_region_pressure_map(const Garment& garment,
                                                 const std::vector<std::optional<WearFigures>>& wear,
                                                 const PressureRegion& region);

}  // namespace pattern

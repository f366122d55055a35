// Rows asking two triangles that share a bar for the same rest metric, in default mode.
//
// Balance, pressure and flatness leave a bar whose membrane width is 0 (its two opposite
// angles summing to pi or more, as every diagonal of a grid of rectangles does) without any
// stiffness: its strain changes no force, and the solve may stretch it as far as the other
// rows gain from the shape it gives its two triangles. Where no tension balances the garment
// (a taper), that is a shear: the frictionless tapered sleeve stretched a ring of 43 diagonals
// to strains up to 6.2, and its pattern came out with a kinked band (docs/
// solver.md, "The rest metric's smoothness"). Real fabric resists shear; these rows ask it of
// the rest shape, as a preference among the strain fields the other rows leave nearly open.
//
// Triangle f's rest metric G_f (a symmetric 2 x 2 tensor) is the one under which its edge
// vectors d_k on the body have their relaxed lengths: d_k' G_f d_k = l0_k^2 = l_k^2 / (1 + eps_k)^2.
// For two triangles sharing a bar, both are written in the frame that unfolds the pair about
// the bar (x along it, y across it in each triangle's plane), and the rows are the three
// components of G_f - G_g (the off-diagonal one times sqrt 2, so that their squares sum to the
// Frobenius norm). They vanish exactly where the pair's rest shape is an affine image of the
// pair unfolded, whatever the angle between the two triangles: a uniform scaling on any
// surface, and any uniform rest metric of a flat piece or of a cylinder's development (the FEA
// cylinders' Laplace solution: hoop strain everywhere the same, none along the axis), so that
// they do not move those solutions. A cone stretched evenly around is not affine in its
// development, and there they read about (1 - (1 + eps)^-2) times the angle between
// neighbouring generators. They are smooth in eps; their Jacobian is exact, their Gauss-Newton
// term positive semidefinite, and their own curvature diagonal (NonlinearRows::curvature).
// Pairs with a needle triangle (its height under 1e-3 of the shared bar) are left out: their
// metric's inverse would weigh rounding as much as the shape; so are pairs whose triangle's map
// to its metric is singular (corners so placed that their squared lengths do not fix it).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "pattern/solve/nonlinear_rows.h"
#include "pattern/solve/relax_model.h"

namespace pattern {

struct RestMetricSmoothing {
  struct Pair {
    // The pair's bars (the shared one first, then the four others) and, for each, the three
    // rows' coefficients on l0_b^2 / l_b^2 = 1 / (1 + eps_b)^2, weighted.
    std::array<int, 5> bars{};
    std::array<std::array<double, 3>, 5> coeffs{};
  };
  std::vector<Pair> pairs;  // one per bar between two triangles of a piece
};

// The pairs of `model` (built from its garment's pieces). Each row is weighted `weight` times
// the scale of a strain jump in the balance rows' units: under the membrane model
// 1000 k / h Pa (k the membrane stiffness, h the square root of the pair's mean triangle area,
// mm), so that a jump of the rest metric across one triangle reads as the traction a jump of
// strain as large would leave; under eq. 5, whose balance rows are unit bar forces, 1.
// `weight` 0 gives no pairs. Throws Error(bad_usage) for a negative or non-finite weight.
RestMetricSmoothing build_rest_metric_smoothing(const RelaxModel& model, double weight);

// Three rows per pair, weighted.
NonlinearRows rest_metric_rows(const RestMetricSmoothing& smoothing, const Eigen::VectorXd& eps, int bar_count,
                               bool jacobian);

}  // namespace pattern

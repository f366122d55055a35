// The conformal projection makes lengths exactly flat in a few Newton steps.
#include "pattern/solve/cetm.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "solve/solve_fixtures.h"

namespace pattern {
namespace {

TEST(cetm, hemisphere_lengths_become_flat_in_a_few_newton_steps_with_boundary_kept) {
  CapSpec spec;
  spec.radius = 40;
  spec.edge_length = 6;
  const Garment g = pattern::testing::make_garment({make_hemisphere_cap(spec)}, false);
  const RelaxModel model = build_relax_model(g, {});
  const CetmResult r = conformal_flatten(model, model.lengths);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.max_defect, 1e-12);
  EXPECT_LE(r.iterations, 15);
  const auto sums = relaxed_angle_sums(model, r.lengths);
  for (size_t i = 0; i < sums.size(); ++i)
    if (model.angle_rows[i].interior) EXPECT_NEAR(sums[i], 2 * 3.14159265358979323846, 1e-11);
  const Topology& t = g.pieces[0].topology;
  for (int e = 0; e < t.edge_count(); ++e)
    if (t.is_boundary_edge(e)) EXPECT_EQ(r.lengths[e], model.lengths[e]);
}

// A saddle (negative curvature) flattened with its boundary kept would lengthen interior bars;
// a free piece is shrunk as a whole instead, which keeps it flat.
TEST(cetm, free_saddle_is_shrunk_as_a_whole_to_stay_tensile_and_flat) {
  SaddleSpec spec;
  spec.curvature = 0.02;
  const Garment g = pattern::testing::make_garment({make_saddle(spec)}, false);
  const RelaxModel model = build_relax_model(g, {});
  const TensileFlatResult r = tensile_conformal_flatten(model, std::vector<double>(model.bar_count, 0.0));
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_EQ(r.scaled_pieces, 1);
  double lo = 1e300;
  for (double s : r.strains) lo = std::min(lo, s);
  EXPECT_EQ(lo, 0.0);
  std::vector<double> rest(model.bar_count);
  for (int b = 0; b < model.bar_count; ++b) rest[b] = model.lengths[b] / (1.0 + r.strains[b]);
  const auto sums = relaxed_angle_sums(model, rest);
  for (size_t i = 0; i < sums.size(); ++i)
    if (model.angle_rows[i].interior) EXPECT_NEAR(sums[i], 2 * 3.14159265358979323846, 1e-11);
}

TEST(cetm, saddle_with_sewn_boundary_is_refused_with_the_reason) {
  SaddleSpec spec;
  spec.curvature = 0.02;
  Garment g = pattern::testing::make_garment({make_saddle(spec)}, false);
  Piece& piece = g.pieces[0];
  for (int e = 0; e < piece.topology.edge_count(); ++e)
    if (piece.topology.is_boundary_edge(e)) piece.edge_kind[e] = EdgeKind::sewn;
  const RelaxModel model = build_relax_model(g, {});
  const TensileFlatResult r = tensile_conformal_flatten(model, std::vector<double>(model.bar_count, 0.0));
  EXPECT_TRUE(r.strains.empty());
  EXPECT_NE(r.failure.find("sewn bars"), std::string::npos) << r.failure;
}

}  // namespace
}  // namespace pattern

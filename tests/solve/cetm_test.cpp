// The conformal projection makes lengths exactly flat in a few Newton steps.
#include "pattern/solve/cetm.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace pattern

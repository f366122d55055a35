// Numerical stress cases at full size (ctest label `stress`, from this folder's name): vertex
// noise of 1% and 10%, needles and caps, flat regions, sewn saddles, infeasible pressures,
// contradictory anchors, pressures from 1e-3 to 1e5 Pa, scales from metres to micrometres, a
// thousand anchors, a piece with every boundary sewn, bit-identical reruns.
// The cases live in tests/robustness/stress_cases.h; the fast subset runs by default.
#include <cstdlib>

#include "robustness/stress_cases.h"

namespace pattern::stress {
namespace {

constexpr double fine = 4.0;  // mm edge length at r = 54.75: about 5k faces

// Minutes of work: run only when asked (`PATTERN_STRESS=1 ctest -L stress`), so that a default
// `ctest` that does not exclude the label stays fast. Skipped tests are reported as skipped.
class stress : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::getenv("PATTERN_STRESS")) GTEST_SKIP() << "full-size stress case: set PATTERN_STRESS=1 to run it";
  }
};

TEST_F(stress, vertex_noise_moves_results_continuously) { noise_moves_results_continuously(fine); }
TEST_F(stress, needle_and_cap_triangles_give_finite_results_or_clear_errors) {
  needles_and_caps_give_finite_results_or_clear_errors(fine);
}
TEST_F(stress, pressure_anchor_on_a_flat_region_is_diagnosed) { near_flat_pressure_anchor_is_diagnosed(fine); }
TEST_F(stress, saddle_with_a_sewn_seam_solves) { saddle_with_a_sewn_seam_solves(fine); }
TEST_F(stress, pressure_needing_compression_is_diagnosed) { pressure_needing_compression_is_diagnosed(fine); }
TEST_F(stress, contradictory_anchors_close_together_are_finite) { contradictory_anchors_close_together_are_finite(fine); }
TEST_F(stress, extreme_pressures_give_finite_results) {
  extreme_pressures_give_finite_results(fine, {1e-3, 1e-1, 1e1, 1e3, 1e5});
}
TEST_F(stress, mesh_scale_from_metres_to_micrometres_does_not_change_strains) {
  mesh_scale_does_not_change_strains(fine, {1e3, 1e1, 1.0, 1e-1, 1e-3}, AnchorTarget::pressure);
}
TEST_F(stress, slack_garment_with_one_strain_anchor_is_finite_and_reported) {
  slack_garment_with_one_strain_anchor_is_finite_and_reported(fine);
}
TEST_F(stress, a_thousand_anchors_are_handled) { many_anchors_are_handled(fine / 1.5, 1000); }
TEST_F(stress, piece_with_every_boundary_sewn_solves) { piece_with_every_boundary_sewn_solves(fine); }
TEST_F(stress, rerun_is_bit_identical) { rerun_is_bit_identical(fine); }

}  // namespace
}  // namespace pattern::stress

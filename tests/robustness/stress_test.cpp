// The fast subset of the numerical stress cases (coarse meshes, a few seconds in all); the full
// sizes are in tests/stress/ under the ctest label `stress`.
#include "robustness/stress_cases.h"

namespace pattern::stress {
namespace {

constexpr double coarse = 14.0;  // mm edge length at r = 54.75: a few hundred faces

TEST(stress_fast, vertex_noise_moves_results_continuously) { noise_moves_results_continuously(coarse); }
TEST(stress_fast, needle_and_cap_triangles_give_finite_results_or_clear_errors) {
  needles_and_caps_give_finite_results_or_clear_errors(coarse);
}
TEST(stress_fast, pressure_anchor_on_a_flat_region_is_diagnosed) { near_flat_pressure_anchor_is_diagnosed(coarse); }
TEST(stress_fast, saddle_with_a_sewn_seam_solves) { saddle_with_a_sewn_seam_solves(coarse); }
TEST(stress_fast, pressure_needing_compression_is_diagnosed) { pressure_needing_compression_is_diagnosed(coarse); }
TEST(stress_fast, contradictory_anchors_close_together_are_finite) { contradictory_anchors_close_together_are_finite(coarse); }
TEST(stress_fast, extreme_pressures_give_finite_results) { extreme_pressures_give_finite_results(coarse, {1e-3, 1e5}); }
TEST(stress_fast, mesh_scale_from_metres_to_micrometres_does_not_change_strains) {
  mesh_scale_does_not_change_strains(coarse, {1e3, 1.0, 1e-3}, AnchorTarget::pressure);
  mesh_scale_does_not_change_strains(coarse, {1e3, 1.0, 1e-3}, AnchorTarget::strain);
}
TEST(stress_fast, a_hundred_anchors_are_handled) { many_anchors_are_handled(coarse, 100); }
TEST(stress_fast, piece_with_every_boundary_sewn_solves) { piece_with_every_boundary_sewn_solves(coarse); }
TEST(stress_fast, rerun_is_bit_identical) { rerun_is_bit_identical(coarse); }

}  // namespace
}  // namespace pattern::stress

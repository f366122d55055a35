// Material calibration against the paper's FEA table, and `pattern calibrate` as a user runs it.
#include "pattern/solve/calibrate.h"

#include <gtest/gtest.h>

#include "pattern/error.h"
#include "support/run_tool.h"

namespace pattern {
namespace {

TEST(calibrate, stiffness_from_one_fea_row_is_near_ten_newton_per_metre) {
  const CalibrationResult r = calibrate_membrane_stiffness({paper_fea_table()[2]});  // 64.75 mm, 50 Pa
  EXPECT_NEAR(r.value, 50.0 * 64.75 / 1000.0 / 0.3225, 1e-12);
  EXPECT_NEAR(r.value, 10.04, 0.01);
  EXPECT_NEAR(r.relative_residual[0], 0.0, 1e-12);
}

TEST(calibrate, laplace_fits_all_six_fea_rows_within_a_tenth_of_a_percent) {
  const CalibrationResult r = calibrate_membrane_stiffness(paper_fea_table());
  EXPECT_NEAR(r.value, 10.04, 0.01);
  ASSERT_EQ(r.relative_residual.size(), 6u);
  EXPECT_LT(r.max_relative_residual, 1e-3);
}

TEST(calibrate, paper_eq5_cannot_fit_both_radii_because_it_predicts_no_radius_dependence) {
  const CalibrationResult r = calibrate_paper_s(paper_fea_table(), 8.0);
  // The FEA strain grows with R (0.3225 against 0.2725 at 50 Pa); eq. 5 predicts nearly the
  // same strain for both radii, so the fit misses by several percent.
  EXPECT_NEAR(r.predicted_strain[2] / r.predicted_strain[5], 1.0, 0.01);
  EXPECT_GT(r.max_relative_residual, 0.05);
}

TEST(calibrate, paper_coefficient_is_proportional_to_edge_length) {
  const double c8 = paper_cylinder_coefficient(54.75, 8.0), c4 = paper_cylinder_coefficient(54.75, 4.0);
  EXPECT_NEAR(c8 / c4, 2.0, 0.1);
}

TEST(calibrate, rejects_rows_with_nonpositive_strain) {
  EXPECT_THROW(calibrate_membrane_stiffness({{50, 100, 0.0}}), Error);
  EXPECT_THROW(calibrate_membrane_stiffness({}), Error);
}

TEST(calibrate_command, prints_the_fitted_stiffness_and_every_rows_residual) {
  const auto run = pattern::testing::run_tool({"calibrate", "--paper-table"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("membrane stiffness: 10.04"), std::string::npos) << run.out;
  int rows = 0;
  for (size_t at = run.out.find('%'); at != std::string::npos; at = run.out.find('%', at + 1)) ++rows;
  EXPECT_EQ(rows, 7);  // six rows and the largest residual
}

TEST(calibrate_command, a_malformed_row_is_bad_usage_with_a_hint) {
  const auto run = pattern::testing::run_tool({"calibrate", "--row", "64.75,50"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("has 2 values, not 3"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("hint"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace pattern

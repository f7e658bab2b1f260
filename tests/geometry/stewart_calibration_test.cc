#include "cairn/geometry/stewart_calibration.h"

#include <gtest/gtest.h>

namespace cairn::geometry {
namespace {

double ParamError(const CalibrationParams& a, const CalibrationParams& b) {
  return (a.ToVector() - b.ToVector()).norm();
}

// 2C/2 Case 1: 42 parameters, 8 poses, no measurement noise.
TEST(StewartCalibrationTest, NoiseFreeEightPosesRecoverTheInjectedErrors) {
  const StewartPlatform nominal = CalibrationStudyPlatform();
  CampaignOptions options;
  options.poses = 8;
  const Campaign campaign = SimulateCampaign(nominal, options);
  const double initial = ParamError(CalibrationParams::Nominal(nominal), campaign.truth);
  EXPECT_GT(initial, 1e-3);

  const CalibrationResult lm = CalibrateLegResiduals(nominal, campaign.measurements);
  EXPECT_LT(ParamError(lm.params, campaign.truth), 1e-8);
  ASSERT_GE(lm.rms_history.size(), 3u);
  EXPECT_LT(lm.rms_history[2], 1e-12);  // quadratic convergence: 3 iterations

  const CalibrationResult paper = CalibratePerturbation(nominal, campaign.measurements);
  EXPECT_LT(ParamError(paper.params, campaign.truth), 1e-8);
  // rms_history[k] is the pose error before update k; after 4 updates it is ~0.
  ASSERT_GE(paper.rms_history.size(), 5u);
  EXPECT_LT(paper.rms_history[4], 1e-7);
  EXPECT_GT(paper.forward_solves, 8 * 43);  // s (m + 1) forward solves per iteration

  // Compensation with the identified model drives the real platform where it is asked to go.
  std::vector<PlatformPose> targets;
  for (int k = 0; k < 5; ++k) {
    PlatformPose t = nominal.home;
    t.p_BP.x() += 0.05 * k;
    t.rpy.z() = 0.04 * k;
    targets.push_back(t);
  }
  const PoseError before = CompensatedPoseError(nominal, campaign.truth,
                                                CalibrationParams::Nominal(nominal), targets);
  const PoseError after = CompensatedPoseError(nominal, campaign.truth, lm.params, targets);
  EXPECT_GT(before.position, 1e-3);
  EXPECT_LT(after.position, 1e-9);
  EXPECT_LT(after.orientation, 1e-9);
}

// 2C/2 Case 2: with the theodolite noise, more poses help, and little beyond about 20.
TEST(StewartCalibrationTest, NoisyIdentificationImprovesWithPosesThenLevelsOff) {
  const StewartPlatform nominal = CalibrationStudyPlatform();
  auto mean_error = [&](int poses) {
    double sum = 0;
    for (uint32_t seed = 0; seed < 6; ++seed) {
      CampaignOptions o;
      o.poses = poses;
      o.noise = true;
      o.seed = 50 + seed;
      const Campaign c = SimulateCampaign(nominal, o);
      sum += ParamError(CalibratePerturbation(nominal, c.measurements, 4).params, c.truth);
    }
    return sum / 6;
  };
  const double e8 = mean_error(8), e20 = mean_error(20), e40 = mean_error(40);
  const double initial = ParamError(CalibrationParams::Nominal(nominal),
                                    SimulateCampaign(nominal, {}).truth);
  EXPECT_LT(e20, 0.5 * e8);
  EXPECT_GT(e40, 0.4 * e20);  // levels off
  EXPECT_LT(e20, initial);    // and beats the uncalibrated model
}

}  // namespace
}  // namespace cairn::geometry

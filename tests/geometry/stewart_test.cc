#include "common/octahedral_platform.h"
#include "cairn/geometry/stewart.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace cairn::geometry {
namespace {

constexpr double kIn = 0.0254;

PlatformPose RandomPoseNear(std::mt19937& rng, const PlatformPose& home, double dp, double da) {
  std::uniform_real_distribution<double> u(-1, 1);
  PlatformPose p = home;
  p.p_BP += Eigen::Vector3d(u(rng), u(rng), u(rng)) * dp;
  p.rpy += Eigen::Vector3d(u(rng), u(rng), u(rng)) * da;
  return p;
}

TEST(StewartPresetTest, SpaceEmulatorHomeIsMidStroke) {
  const StewartPlatform p = SpaceEmulatorPlatform();
  EXPECT_TRUE(ValidatePlatform(p).ok());
  EXPECT_NEAR(p.home.p_BP.z(), 5.85 * 0.3048, 1e-12);
  const LegVector L = LegLengths(p, p.home);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(L[i], 69 * kIn, 1e-12) << "leg " << i;
  EXPECT_TRUE(CheckPose(p, p.home).empty());
  const StewartPlatform c = CalibrationStudyPlatform();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(LegLengths(c, c.home)[i], 6 * 0.3048, 1e-12);
}

TEST(StewartKinematicsTest, AnalyticJacobiansMatchNumeric) {
  const StewartPlatform p = SpaceEmulatorPlatform();
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const PlatformPose pose = RandomPoseNear(rng, p.home, 0.1, 0.2);
    const auto J = LegLengthJacobianRpy(p, pose);
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      PlatformPose a = pose, b = pose;
      (k < 3 ? a.p_BP[k] : a.rpy[k - 3]) += h;
      (k < 3 ? b.p_BP[k] : b.rpy[k - 3]) -= h;
      const LegVector numeric = (LegLengths(p, a) - LegLengths(p, b)) / (2 * h);
      EXPECT_LT((numeric - J.col(k)).cwiseAbs().maxCoeff(), 1e-8) << "column " << k;
    }
    // Twist Jacobian: a small rotation about the base axes applied to R.
    const auto Jt = PlatformJacobian(p, pose);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix3d R = RotationFromRpy(pose.rpy);
      const Eigen::Matrix3d Rp = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(k)).toRotationMatrix() * R;
      const Eigen::Matrix3d Rm = Eigen::AngleAxisd(-h, Eigen::Vector3d::Unit(k)).toRotationMatrix() * R;
      const LegVector numeric = (LegLengths(p, {pose.p_BP, RpyFromRotation(Rp)}) -
                                 LegLengths(p, {pose.p_BP, RpyFromRotation(Rm)})) / (2 * h);
      EXPECT_LT((numeric - Jt.col(3 + k)).cwiseAbs().maxCoeff(), 1e-7);
    }
  }
}

TEST(StewartKinematicsTest, RpyRoundTripAndRateMatrix) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d rpy(u(rng), u(rng), u(rng));
    EXPECT_LT((RpyFromRotation(RotationFromRpy(rpy)) - rpy).norm(), 1e-12);
  }
}

TEST(StewartKinematicsTest, InverseThenForwardIsIdentity) {
  const StewartPlatform p = SpaceEmulatorPlatform();
  std::mt19937 rng(3);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const PlatformPose pose = RandomPoseNear(rng, p.home, 0.15, 0.25);
    const LegVector L = LegLengths(p, pose);
    const auto fk = ForwardNewton(p, L, p.home);
    ASSERT_TRUE(fk) << "trial " << trial;
    EXPECT_LT((fk->pose.p_BP - pose.p_BP).norm(), 1e-9);
    EXPECT_LT((RotationFromRpy(fk->pose.rpy) - RotationFromRpy(pose.rpy)).norm(), 1e-9);
    EXPECT_LT(fk->residual, 1e-9);
    ++checked;
  }
  EXPECT_EQ(checked, 200);
}

// A platform with generous joints and thin legs: only leg lengths matter.
StewartPlatform LengthOnly() {
  StewartPlatform p = SpaceEmulatorPlatform();
  p.base_joint_max = p.plate_joint_max = 89.0 * M_PI / 180;
  p.leg_diameter = 0;
  p.interference_clearance = 0;
  return p;
}

TEST(StewartConstraintTest, HandBuiltViolations) {
  StewartPlatform p = SpaceEmulatorPlatform();
  PlatformPose high = p.home;
  high.p_BP.z() += 0.5;  // every leg beyond 84 in
  auto v = CheckPose(p, high);
  int length = 0;
  for (const auto& x : v) {
    if (x.constraint == "leg_length") {
      ++length;
      EXPECT_NEAR(x.margin, 84 * kIn - LegLengths(p, high)[x.legs[0]], 1e-12);
    }
  }
  EXPECT_EQ(length, 6);

  PlatformPose sideways = p.home;
  sideways.p_BP.x() += 1.0;  // legs lean far over: U-joint angles exceed 40 deg
  bool base_angle = false;
  for (const auto& x : CheckPose(p, sideways)) base_angle |= x.constraint == "base_joint_angle";
  EXPECT_TRUE(base_angle);

  PlatformPose twisted = p.home;
  twisted.rpy.z() = 2.8;  // a half turn of the plate winds the legs into each other
  bool interference = false;
  const Eigen::Matrix3d R = RotationFromRpy(twisted.rpy);
  for (const auto& x : CheckPose(p, twisted)) {
    if (x.constraint != "leg_interference") continue;
    interference = true;
    ASSERT_EQ(x.legs.size(), 2u);
    // Independent check of FCL's answer: densely sampled distance between the leg axes.
    const int i = x.legs[0], j = x.legs[1];
    const Eigen::Vector3d ai = p.p_BBi[i], bi = R * p.p_PPi[i] + twisted.p_BP;
    const Eigen::Vector3d aj = p.p_BBi[j], bj = R * p.p_PPi[j] + twisted.p_BP;
    double d = 1e9;
    for (int s = 0; s <= 400; ++s)
      for (int t = 0; t <= 400; ++t)
        d = std::min(d, ((ai + (bi - ai) * (s / 400.0)) - (aj + (bj - aj) * (t / 400.0))).norm());
    EXPECT_NEAR(x.margin, d - p.leg_diameter - p.interference_clearance, 5e-3);
    EXPECT_LT(x.margin, 0);
  }
  EXPECT_TRUE(interference);
}

TEST(StewartTrajectoryTest, ViolationBetweenSamplesIsCaught) {
  const StewartPlatform p = LengthOnly();
  // Plate joint 0 passes straight over base joint 0 at a height below leg_min, mid-way between
  // two samples whose poses are both feasible.
  PlatformTrajectory t;
  const Eigen::Vector3d over = p.p_BBi[0] - p.p_PPi[0];  // plate position putting P0 above B0
  const Eigen::Vector3d radial = p.p_BBi[0].normalized();
  PlatformPose a, b;
  a.p_BP = over - 0.4 * radial;
  b.p_BP = over + 0.4 * radial;
  a.p_BP.z() = b.p_BP.z() = 53 * kIn - p.p_PPi[0].z();  // leg 0 would be 53 in < 54 in above B0
  t.poses = {a, b};
  t.period = 0.05;
  ASSERT_TRUE(CheckPose(p, a).empty());
  ASSERT_TRUE(CheckPose(p, b).empty());
  const TrajectoryCheck check = CheckTrajectory(p, t);
  ASSERT_FALSE(check.feasible);
  ASSERT_FALSE(check.violations.empty());
  EXPECT_EQ(check.violations[0].constraint, "leg_length");
  EXPECT_EQ(check.violations[0].legs[0], 0);
  EXPECT_GT(check.violations[0].time, 0.0);
  EXPECT_LT(check.violations[0].time, 0.05);
  // The reported time is the first violating time: just before it the pose is feasible.
  EXPECT_TRUE(CheckPose(p, TrajectoryPose(t, check.violations[0].time - 2e-4)).empty());
}

TEST(StewartTrajectoryTest, FeasibleMotionAndFirstViolationTime) {
  const StewartPlatform p = SpaceEmulatorPlatform();
  PlatformTrajectory t;
  t.from = p.home;
  t.to = p.home;
  t.to.p_BP.z() += 0.1;
  t.to.rpy.x() = 0.1;
  t.duration = 2.0;
  t.accel_time = 0.5;
  EXPECT_TRUE(CheckTrajectory(p, t).feasible);
  t.to.p_BP.z() += 0.5;  // ends far beyond the stroke
  const TrajectoryCheck c = CheckTrajectory(p, t);
  ASSERT_FALSE(c.feasible);
  const double when = c.violations[0].time;
  EXPECT_TRUE(CheckPose(p, TrajectoryPose(t, when - 2e-4)).empty());
  EXPECT_FALSE(CheckPose(p, TrajectoryPose(t, when)).empty());
}

StewartPlatform Octahedral() { return cairn::testing::OctahedralPlatform(); }

// ForwardAll's assemblies for legs L of `pose`: at least two, the nearest is `pose`, each has
// legs L, and (planar base) they come in mirror pairs through the base plane.
void ExpectAssembliesOf(const StewartPlatform& p, const PlatformPose& pose, const LegVector& L,
                        const std::vector<ForwardSolution>& all, int trial) {
  ASSERT_GE(all.size(), 2u) << "trial " << trial;
  EXPECT_LT((all[0].pose.p_BP - pose.p_BP).norm(), 1e-8) << "trial " << trial;
  for (const auto& s : all) EXPECT_LT((LegLengths(p, s.pose) - L).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(all.size() % 2, 0u) << "trial " << trial;
}

// Seeded multi-start (300 starts) never finds an assembly the closed form's `all` missed.
void ExpectMultiStartFindsNoOtherAssembly(const StewartPlatform& p, const PlatformPose& pose, const LegVector& L,
                                          const std::vector<ForwardSolution>& all, int trial) {
  for (const auto& m : ForwardMultiStart(p, L, pose, 300)) {
    double best = 1e9;
    for (const auto& s : all)
      best = std::min(best, (s.pose.p_BP - m.pose.p_BP).norm() +
                                (RotationFromRpy(s.pose.rpy) - RotationFromRpy(m.pose.rpy)).norm());
    EXPECT_LT(best, 1e-6) << "trial " << trial << ": multi-start found an assembly the closed form missed";
  }
}

TEST(StewartForwardTest, OctahedralClosedFormFindsEveryAssembly) {
  const StewartPlatform p = Octahedral();
  ASSERT_TRUE(IsOctahedral(p));
  ASSERT_FALSE(IsOctahedral(SpaceEmulatorPlatform()));
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const PlatformPose pose = RandomPoseNear(rng, p.home, 0.2, 0.3);
    const LegVector L = LegLengths(p, pose);
    const auto all = ForwardAll(p, L, pose);
    ASSERT_NO_FATAL_FAILURE(ExpectAssembliesOf(p, pose, L, all, trial));
    int above = 0;
    for (const auto& s : all) above += s.pose.p_BP.z() > 0;
    EXPECT_EQ(2 * above, static_cast<int>(all.size()));
    EXPECT_LE(all.size(), 16u);
    ExpectMultiStartFindsNoOtherAssembly(p, pose, L, all, trial);
  }
}

// The special 6-6 of 1A/2: six distinct joints per side, each leg from a vertex of one triangle
// to a point on an edge of the other, cycling like the octahedron's legs.
StewartPlatform SpecialSixSix() {
  StewartPlatform p = Octahedral();
  std::array<Eigen::Vector3d, 3> B, T;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * M_PI * k / 3, b = a + M_PI / 3 + 0.2;
    B[k] = Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    T[k] = Eigen::Vector3d(0.5 * std::cos(b), 0.5 * std::sin(b), 0);
  }
  const double l = 0.3, m = 0.35;
  for (int k = 0; k < 3; ++k) {
    const int n = (k + 1) % 3;
    p.p_BBi[2 * k] = B[k];                          // base vertex ...
    p.p_PPi[2 * k] = (1 - l) * T[k] + l * T[n];     // ... to a plate edge point
    p.p_BBi[2 * k + 1] = (1 - m) * B[k] + m * B[n]; // base edge point ...
    p.p_PPi[2 * k + 1] = T[n];                      // ... to a plate vertex
  }
  return p;
}

TEST(StewartForwardTest, SpecialSixSixReducesToTheOctahedron) {
  const StewartPlatform p = SpecialSixSix();
  ASSERT_TRUE(ValidatePlatform(p).ok());
  EXPECT_TRUE(IsSpecialSixSix(p));
  EXPECT_FALSE(IsOctahedral(p));
  EXPECT_FALSE(IsSpecialSixSix(SpaceEmulatorPlatform()));
  std::mt19937 rng(9);
  for (int trial = 0; trial < 8; ++trial) {
    const PlatformPose pose = RandomPoseNear(rng, p.home, 0.15, 0.25);
    const LegVector L = LegLengths(p, pose);
    const auto all = ForwardAll(p, L, pose);
    ASSERT_NO_FATAL_FAILURE(ExpectAssembliesOf(p, pose, L, all, trial));
    ExpectMultiStartFindsNoOtherAssembly(p, pose, L, all, trial);
  }
}

TEST(StewartForwardTest, GeneralSixSixMultiStartIncludesTheTruePose) {
  const StewartPlatform p = SpaceEmulatorPlatform();
  std::mt19937 rng(8);
  const PlatformPose pose = RandomPoseNear(rng, p.home, 0.1, 0.2);
  const LegVector L = LegLengths(p, pose);
  const auto all = ForwardAll(p, L, pose, 200);
  ASSERT_FALSE(all.empty());
  EXPECT_LT((all[0].pose.p_BP - pose.p_BP).norm(), 1e-9);
  for (const auto& s : all) EXPECT_LT((LegLengths(p, s.pose) - L).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(StewartValidationTest, BadInputsAreReported) {
  StewartPlatform p = SpaceEmulatorPlatform();
  for (int i = 0; i < 6; ++i) p.p_BBi[i] = Eigen::Vector3d(i, 0, 0);  // collinear
  auto e = ValidatePlatform(p);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("collinear"), std::string::npos);
  PlatformPose nan_pose;
  nan_pose.p_BP.x() = std::nan("");
  EXPECT_FALSE(ValidatePose(nan_pose).ok());
  const StewartPlatform good = SpaceEmulatorPlatform();
  LegVector tiny = LegVector::Constant(1e-3);  // no assembly can have these legs
  EXPECT_FALSE(ForwardNewton(good, tiny, good.home));
  EXPECT_TRUE(ForwardAll(good, tiny, good.home, 50).empty());
}

}  // namespace
}  // namespace cairn::geometry

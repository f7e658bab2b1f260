#include "cairn/geometry/singularity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cairn/geometry/serial_chain.h"
#include "cairn/geometry/symbolic_singularity.h"

namespace cairn::geometry {
namespace {

constexpr double k90 = M_PI / 2;
using R = JointType;

std::vector<SymbolicDhJoint> Example1() {  // 2B/1 Table 1, RPRR
  return {{R::kRevolute, "0", "0", "0", "1.5707963267948966"},
          {R::kPrismatic, "0", "1.5707963267948966", "0", "1.5707963267948966"},
          {R::kRevolute, "0", "0", "0", "1.5707963267948966"},
          {R::kRevolute, "0", "0", "0", "0"}};
}
std::vector<SymbolicDhJoint> Example2() {  // 2B/1 Table 2, RRRP, with symbolic a2, a3
  return {{R::kRevolute, "0", "0", "0", "1.5707963267948966"},
          {R::kRevolute, "0", "0", "a2", "1.5707963267948966"},
          {R::kRevolute, "0", "0", "a3", "1.5707963267948966"},
          {R::kPrismatic, "0", "0", "0", "0"}};
}

std::vector<std::string> Rows(const std::vector<int>& rows) {
  std::vector<std::string> out;
  for (int r : rows) out.push_back(TwistRowName(r));
  return out;
}

TEST(Singularity, CombinationsCountsAndOrder) {
  EXPECT_EQ(Combinations(6, 4).size(), 15u);
  EXPECT_EQ(Combinations(6, 6).size(), 1u);
  EXPECT_EQ(Combinations(6, 2).front(), (std::vector<int>{0, 1}));
  EXPECT_EQ(Combinations(6, 2).back(), (std::vector<int>{4, 5}));
}

TEST(Singularity, BinetCauchyEqualsTheDirectDeterminant) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1), w(0.2, 3);
  for (int n = 1; n <= 6; ++n) {
    const Eigen::MatrixXd J = Eigen::MatrixXd::NullaryExpr(6, n, [&] { return u(rng); });
    Eigen::VectorXd S(6);
    for (int i = 0; i < 6; ++i) S[i] = w(rng);
    const auto r = AnalyzeSingularity(J, S);
    const Eigen::MatrixXd S2 = S.array().square().matrix().asDiagonal();
    const double direct = (J.transpose() * S2 * J).determinant();
    EXPECT_NEAR(r.det_weighted, direct, 1e-10 * std::abs(direct)) << "n=" << n;
    EXPECT_EQ(r.rank, n);
    EXPECT_FALSE(r.singular);
  }
}

// 2B/1 Example 1, numerically: the three non-zero minors of eq. 2-6 and their task spaces.
TEST(Singularity, Example1NumericMinorsMatchEq2_6) {
  SerialChain c;
  c.joints = {{R::kRevolute, 0, 0, 0, k90}, {R::kPrismatic, 0, k90, 0, k90}, {R::kRevolute, 0, 0, 0, k90},
              {R::kRevolute, 0, 0, 0, 0}};
  Eigen::VectorXd q(4);
  q << 0.3, 0.8, 0.6, -0.4;
  const auto r = AnalyzeSingularity(Jacobian(c, q, 2, 2));
  int nonzero = 0;
  for (const auto& m : r.minors) {
    if (std::abs(m.det) < 1e-12) continue;
    ++nonzero;
    const auto rows = Rows(m.rows);
    if (rows == std::vector<std::string>{"vy", "vz", "wx", "wz"}) EXPECT_NEAR(m.det * m.det, std::pow(0.8 * std::sin(0.6), 2), 1e-12);
    else if (rows == std::vector<std::string>{"vy", "vz", "wy", "wz"}) EXPECT_NEAR(m.det * m.det, std::pow(0.8 * std::cos(0.6), 2), 1e-12);
    else if (rows == std::vector<std::string>{"vy", "wx", "wy", "wz"}) EXPECT_NEAR(m.det * m.det, std::pow(std::cos(0.6), 2), 1e-12);
    else ADD_FAILURE() << "unexpected non-zero minor " << rows[0] << rows[1] << rows[2] << rows[3];
  }
  EXPECT_EQ(nonzero, 3);
  EXPECT_FALSE(r.singular);
  q[1] = 0;
  q[2] = k90;  // d2 = 0 and c3 = 0 together: all three vanish
  EXPECT_TRUE(AnalyzeSingularity(Jacobian(c, q, 2, 2)).singular);
}

TEST(SymbolicSingularity, Example1NoSurfaceWhenTheSlideCannotReachZero) {
  // The paper assumes d2 != 0; say so with the joint's limits.
  const std::vector<std::pair<double, double>> limits = {{-3, 3}, {0.2, 1.0}, {-3, 3}, {-3, 3}};
  const auto s = AnalyzeSingularitySymbolic(Example1(), limits, 2, 2);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(s->jacobian[2][0], "d2");
  EXPECT_EQ(s->jacobian[3][3], "s3");
  EXPECT_EQ(s->jacobian[4][3], "-c3");
  EXPECT_EQ(s->surface, "none");
  int nonzero = 0;
  for (const auto& m : s->minors) nonzero += !m.identically_zero;
  EXPECT_EQ(nonzero, 3);
  // Without limits the slide can sit at d2 = 0, and then c3 = 0 is singular.
  const auto free = AnalyzeSingularitySymbolic(Example1(), {}, 2, 2);
  ASSERT_TRUE(free) << free.message();
  EXPECT_EQ(free->surface_sets.size(), 1u);
  EXPECT_EQ(free->surface_sets[0], (std::vector<std::string>{"c3", "d2"}));
}

TEST(SymbolicSingularity, Example2SurfaceIsS2SquaredPlusS3Squared) {
  const auto s = AnalyzeSingularitySymbolic(Example2(), {}, 2, 2);
  ASSERT_TRUE(s) << s.message();
  ASSERT_EQ(s->surface_sets.size(), 1u) << s->surface;
  EXPECT_EQ(s->surface_sets[0], (std::vector<std::string>{"s2", "s3"})) << s->surface;
  EXPECT_EQ(s->surface, "s2^2+s3^2 = 0");
  int nonzero = 0;
  for (const auto& m : s->minors) nonzero += !m.identically_zero;
  EXPECT_EQ(nonzero, 6);  // six four-dimensional task spaces (eq. 2-8)
  for (const auto& m : s->minors)
    if (Rows(m.rows) == std::vector<std::string>{"vx", "vy", "vz", "wz"}) {
      // eq. 2-8 first term: a2^4 c2^2 s3^2 -> the task space of the linear velocity, S_r1 = c2 s3 (eq. 2-10).
      const auto v = EvaluateSymbolic(m.expr, {{"a2", 0.7}, {"c2", std::cos(0.4)}, {"s2", std::sin(0.4)},
                                               {"c3", std::cos(1.1)}, {"s3", std::sin(1.1)}, {"a3", 0.2}, {"d4", 0.3}});
      ASSERT_TRUE(v) << v.message();
      EXPECT_NEAR(*v * *v, std::pow(0.7, 4) * std::pow(std::cos(0.4) * std::sin(1.1), 2), 1e-12) << m.expr;
    }
}

TEST(SymbolicSingularity, Example3SameSurfaceAtFrameThree) {
  const auto s = AnalyzeSingularitySymbolic(Example2(), {}, 3, 3);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(s->surface, "s2^2+s3^2 = 0");
}

// Symbolic minors agree with the numeric ones at random configurations.
TEST(SymbolicSingularity, MinorsEvaluateToTheNumericDeterminants) {
  const auto s = AnalyzeSingularitySymbolic(Example2(), {}, 3, 3);
  ASSERT_TRUE(s) << s.message();
  SerialChain c;
  c.joints = {{R::kRevolute, 0, 0, 0, k90}, {R::kRevolute, 0, 0, 0.7, k90}, {R::kRevolute, 0, 0, 0.2, k90},
              {R::kPrismatic, 0, 0, 0, 0}};
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int t = 0; t < 5; ++t) {
    Eigen::VectorXd q(4);
    q << u(rng), u(rng), u(rng), u(rng);
    const auto num = AnalyzeSingularity(Jacobian(c, q, 3, 3));
    std::map<std::string, double> vals = {{"a2", 0.7}, {"a3", 0.2}, {"d4", q[3]}};
    for (int i = 0; i < 3; ++i) {
      vals["c" + std::to_string(i + 1)] = std::cos(q[i]);
      vals["s" + std::to_string(i + 1)] = std::sin(q[i]);
    }
    for (size_t k = 0; k < num.minors.size(); ++k) {
      const auto v = EvaluateSymbolic(s->minors[k].expr, vals);
      ASSERT_TRUE(v) << v.message();
      EXPECT_NEAR(*v, num.minors[k].det, 1e-10) << s->minors[k].expr;
    }
  }
}

// Ling & Huang 2B/3: the Stanford arm's Jacobian at frame 3 has determinant -d3^2 s2 s5.
TEST(SymbolicSingularity, StanfordArmDeterminant) {
  const std::string m90 = "-1.5707963267948966", p90 = "1.5707963267948966";
  std::vector<SymbolicDhJoint> j = {{R::kRevolute, "d1", "0", "0", m90}, {R::kRevolute, "d2", "0", "0", p90},
                                    {R::kPrismatic, "0", m90, "0", "0"},  {R::kRevolute, "0", "0", "0", m90},
                                    {R::kRevolute, "0", "0", "0", p90},   {R::kRevolute, "d6", "0", "0", "0"}};
  const auto s = AnalyzeSingularitySymbolic(j, {}, 3, 3);
  ASSERT_TRUE(s) << s.message();
  ASSERT_EQ(s->minors.size(), 1u);
  std::map<std::string, double> v = {{"d3", 0.7}, {"s2", 0.3}, {"s5", -0.6}, {"c2", 0.95}, {"c5", 0.8},
                                     {"d1", 0.2}, {"d2", 0.4}, {"d6", 0.1}, {"c4", 0.6}, {"s4", 0.8},
                                     {"c1", 1}, {"s1", 0}, {"c6", 1}, {"s6", 0}};
  const auto det = EvaluateSymbolic(s->minors[0].expr, v);
  ASSERT_TRUE(det) << det.message();
  EXPECT_NEAR(std::abs(*det), 0.7 * 0.7 * 0.3 * 0.6, 1e-12) << s->minors[0].expr;
  EXPECT_NE(s->surface.find("s2 = 0"), std::string::npos) << s->surface;
  EXPECT_NE(s->surface.find("s5 = 0"), std::string::npos) << s->surface;
  EXPECT_NE(s->surface.find("d3 = 0"), std::string::npos) << s->surface;
}

TEST(SymbolicSingularity, RejectsBadInput) {
  std::string error;
  EXPECT_FALSE(AnalyzeSingularitySymbolic({}, {}, 0, 0).ok());
  auto j = Example1();
  j[0].a = "2*x";  // not a number or a name
  error = AnalyzeSingularitySymbolic(j, {}, 2, 2).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("2*x"), std::string::npos);
  EXPECT_FALSE(AnalyzeSingularitySymbolic(Example1(), {}, 9, 2).ok());
}

}  // namespace
}  // namespace cairn::geometry

namespace cairn::geometry {
namespace {

// PUMA 560 (standard DH as in Corke's toolbox): singular at the wrist (s5 = 0), at the elbow
// (a3 s3 + d4 c3 = 0: forearm and wrist offset in line with the upper arm) and at the shoulder (wrist centre on
// axis 1) — its known singular configurations.
TEST(Singularity, Puma560KnownSingularConfigurations) {
  const double a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318;
  SerialChain c;
  c.joints = {{R::kRevolute, 0, 0, 0, k90},        {R::kRevolute, 0, 0, a2, 0},
              {R::kRevolute, d3, 0, a3, -k90},     {R::kRevolute, d4, 0, 0, k90},
              {R::kRevolute, 0, 0, 0, -k90},       {R::kRevolute, 0, 0, 0, 0}};
  Eigen::VectorXd q(6);
  q << 0.3, -0.7, 0.4, 0.2, 0.8, -0.5;
  EXPECT_FALSE(AnalyzeSingularity(Jacobian(c, q, 6, 0)).singular);
  Eigen::VectorXd wrist = q;
  wrist[4] = 0;
  EXPECT_TRUE(AnalyzeSingularity(Jacobian(c, wrist, 6, 0)).singular);
  Eigen::VectorXd elbow = q;
  elbow[2] = -std::atan2(d4, a3);  // a3 s3 + d4 c3 = 0 in this DH sign convention
  const auto e = AnalyzeSingularity(Jacobian(c, elbow, 4, 4));
  EXPECT_TRUE(e.singular) << e.sigma_min;
  // Shoulder: the wrist centre's projection reaches axis 1 (with the d3 offset it stays d3 away):
  // a2 c2 + a3 c23 - d4 s23 = 0, solved for theta2 by bisection.
  auto f = [&](double t2) { return a2 * std::cos(t2) + a3 * std::cos(t2 + q[2]) - d4 * std::sin(t2 + q[2]); };
  double lo = 0.0, hi = 1.5;
  ASSERT_LT(f(lo) * f(hi), 0);
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (f(lo) * f(mid) <= 0) hi = mid;
    else lo = mid;
  }
  Eigen::VectorXd shoulder = q;
  shoulder[1] = 0.5 * (lo + hi);
  const auto sh = AnalyzeSingularity(Jacobian(c, shoulder, 4, 4));
  EXPECT_TRUE(sh.singular) << "theta2 " << shoulder[1] << " sigma_min " << sh.sigma_min;

}

}  // namespace
}  // namespace cairn::geometry

namespace cairn::geometry {
namespace {

// A fixed DH angle far outside any turn (1e300 rad, or 1e20 quarter turns): cos/sin are taken
// numerically instead of through a quarter-turn count that does not fit a long (undefined
// behaviour the query_idl fuzzer found; UBSan halts this test if it comes back).
TEST(SymbolicSingularity, HugeFixedAnglesAreNumbersNotUndefinedBehaviour) {
  for (const char* angle : {"1e300", "-1e300", "1.5707963267948966e20"}) {
    std::vector<SymbolicDhJoint> joints(2);
    joints[0].a = "a1";
    joints[1].a = "a2";
    joints[1].alpha = angle;
    const auto s = AnalyzeSingularitySymbolic(joints, {}, 2, 2);
    ASSERT_TRUE(s) << angle << ": " << s.message();
    EXPECT_FALSE(s->det_weighted.empty()) << angle;
  }
}

}  // namespace
}  // namespace cairn::geometry

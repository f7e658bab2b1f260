// Schwartz & Doty 1B/1 §3.2: the two-mass manipulator of Figure 1, eqs. 19-40.
#include "cairn/geometry/state_transfer.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

namespace cairn::geometry {
namespace {

constexpr double k1 = 5, k2 = 5, M1 = 1, M2 = 2, c2 = 10, r = 1, T = 0.5;  // eq. 26

Eigen::MatrixXd A() {  // eq. 20
  Eigen::MatrixXd a(4, 4);
  a << 0, 0, 1, 0,  //
      0, 0, 0, 1,   //
      -k1 / M1, k1 / M1, 0, 0,  //
      k1 / M2, -(k1 + k2) / M2, 0, -c2 / M2;
  return a;
}
Eigen::MatrixXd B(double tau_s = 1, double f_s = 1) {  // eqs. 21, 33
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(4, 2);
  b(2, 0) = -tau_s / (r * M1);
  b(3, 1) = f_s / M2;
  return b;
}
Eigen::Vector4d X0() { return {0.1, 0.1, 1.0, 1.0}; }
Eigen::Vector4d Xf() { return {0.0, 0.0, 2.0, 2.0}; }

StateTransferProblem Problem(const Eigen::MatrixXd& b, int steps, InverseKind kind) {
  StateTransferProblem p;
  p.system = ZeroOrderHold(A(), b, T);
  p.x0 = X0();
  p.xf = Xf();
  p.steps = steps;
  p.inverse = kind;
  return p;
}

// Compares to the paper's 4 significant digits.
void ExpectPrinted(double got, double printed, const std::string& what) {
  EXPECT_NEAR(got, printed, 6e-4 * std::abs(printed) + 1e-5)
      << what;
}

TEST(StateTransfer, ZeroOrderHoldReproducesEqs27And28) {
  const auto d = ZeroOrderHold(A(), B(), T);
  Eigen::MatrixXd Ad(4, 4), Bd(4, 2);
  Ad << 0.4561, 0.5243, 0.4042, 0.05447,  //
      0.1260, 0.7284, 0.02723, 0.1523,    //
      -1.885, 1.749, 0.4561, 0.2520,      //
      0.2445, -0.6251, 0.1260, -0.03281;
  Bd << -0.1127, 0.003917, -0.003917, 0.02911, -0.4042, 0.02723, -0.02723, 0.07613;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) ExpectPrinted(d.Ad(i, j), Ad(i, j), "Ad");
    for (int j = 0; j < 2; ++j) ExpectPrinted(d.Bd(i, j), Bd(i, j), "Bd");
  }
}

TEST(StateTransfer, TwoStepControlEq29ReachesTheFinalState) {
  for (auto kind : {InverseKind::kWeighted, InverseKind::kPseudo}) {
    const auto s = SolveStateTransfer(Problem(B(), 2, kind));
    EXPECT_EQ(s.rank, 4);
    EXPECT_LT((s.x_final - Xf()).norm(), 1e-9);
    ExpectPrinted(s.inputs[1][0], -8.420, "tau1(1)");
    ExpectPrinted(s.inputs[1][1], 21.64, "f2(1)");
    ExpectPrinted(s.inputs[0][0], 4.301, "tau1(0)");
    // The paper prints f2(0) = -23.64, which misses xf; the exact solution is:
    ExpectPrinted(s.inputs[0][1], -23.94, "f2(0) (paper: -23.64, a misprint)");
  }
}

TEST(StateTransfer, PrintedF20DoesNotReachTheFinalState) {
  const auto d = ZeroOrderHold(A(), B(), T);
  auto reach = [&](double f20) {
    const Eigen::Vector2d u0(4.301, f20), u1(-8.420, 21.64);
    return (d.Ad * (d.Ad * X0() + d.Bd * u0) + d.Bd * u1 - Xf()).norm();
  };
  // Rounding to 4 digits alone leaves ~1e-3; the printed -23.64 misses by 30x that.
  EXPECT_LT(reach(-23.94), 1.5e-3);
  EXPECT_GT(reach(-23.64), 20 * reach(-23.94));
}

TEST(StateTransfer, ThreeStepPseudoInverseEq30AndItsScalingFailureEq37) {
  const auto s = SolveStateTransfer(Problem(B(), 3, InverseKind::kPseudo));
  EXPECT_LT((s.x_final - Xf()).norm(), 1e-9);
  const double eq30[3][2] = {{7.492, -8.659}, {-4.884, -11.09}, {-2.157, 21.43}};  // u(0), u(1), u(2)
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) ExpectPrinted(s.inputs[i][j], eq30[i][j], "eq30");
  // Torque in N-dm (eq. 34): the pseudo-inverse answer changes (eq. 37) ...
  const auto sd = SolveStateTransfer(Problem(B(0.1, 1), 3, InverseKind::kPseudo));
  const double eq37[3][2] = {{42.82, -6.653}, {-15.98, -15.81}, {-55.02, 21.33}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) ExpectPrinted(sd.inputs[i][j], eq37[i][j], "eq37");
  EXPECT_GT(std::abs(sd.inputs[0][0] / 10 - s.inputs[0][0]), 1.0);
  // ... while two steps (full rank, eq. 36) and the weighted inverse with the matching input metric
  // give the same physical torques.
  const auto s2 = SolveStateTransfer(Problem(B(0.1, 1), 2, InverseKind::kPseudo));
  ExpectPrinted(s2.inputs[1][0], -84.20, "eq36 tau1(1)");
  ExpectPrinted(s2.inputs[0][0], 43.01, "eq36 tau1(0)");
  auto w = Problem(B(), 3, InverseKind::kWeighted);
  w.metric_input = Eigen::Vector2d(1.0, 3.0).asDiagonal().toDenseMatrix();
  auto wd = Problem(B(0.1, 1), 3, InverseKind::kWeighted);
  // u' = S u with S = diag(10, 1): the metric transforms as Mu' = S^-T Mu S^-1.
  wd.metric_input = Eigen::Vector2d(1.0 / 100, 3.0).asDiagonal().toDenseMatrix();
  const auto a = SolveStateTransfer(w), b = SolveStateTransfer(wd);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b.inputs[i][0], 10 * a.inputs[i][0], 1e-8);
    EXPECT_NEAR(b.inputs[i][1], a.inputs[i][1], 1e-8);
  }
}

// Single input f2, three steps: P is 4 x 3 (full column rank); the energy metric of eq. 38 gives
// the same answer in x = [v w v' w'] and x' = [z w z' w'] (eq. 40); the pseudo-inverse does not.
TEST(StateTransfer, SingleInputThreeStepWithEnergyMetricEq38To40) {
  Eigen::MatrixXd b = B().col(1);
  Eigen::MatrixXd Mx(4, 4), Tm(4, 4);
  Mx << k1, -k1, 0, 0, -k1, k1 + k2, 0, 0, 0, 0, M1, 0, 0, 0, 0, M2;
  Tm << 1, -1, 0, 0, 0, 1, 0, 0, 0, 0, 1, -1, 0, 0, 0, 1;
  const Eigen::MatrixXd Ti = Tm.inverse();

  auto p = Problem(b, 3, InverseKind::kWeighted);
  p.metric_state = Mx;
  auto pp = p;  // primed coordinates
  pp.system.Ad = Tm * p.system.Ad * Ti;
  pp.system.Bd = Tm * p.system.Bd;
  pp.x0 = Tm * p.x0;
  pp.xf = Tm * p.xf;
  pp.metric_state = Ti.transpose() * Mx * Ti;
  Eigen::MatrixXd Mx_printed(4, 4);  // eq. 39
  Mx_printed << k1, 0, 0, 0, 0, k2, 0, 0, 0, 0, M1, M1, 0, 0, M1, M1 + M2;
  EXPECT_LT((*pp.metric_state - Mx_printed).norm(), 1e-12);

  const auto g = SolveStateTransfer(p), gp = SolveStateTransfer(pp);
  EXPECT_EQ(g.rank, 3);
  // mu is printed newest first: [u(2), u(1), u(0)].
  const double mu_g[3] = {17.78, 0.7317, 0.7846};
  for (int i = 0; i < 3; ++i) {
    ExpectPrinted(g.inputs[2 - i][0], mu_g[i], "mu_g");
    EXPECT_NEAR(gp.inputs[2 - i][0], g.inputs[2 - i][0], 1e-9);
  }
  p.inverse = pp.inverse = InverseKind::kPseudo;
  const auto q = SolveStateTransfer(p), qp = SolveStateTransfer(pp);
  const double mu_p[3] = {28.46, 33.09, -31.28}, mu_pp[3] = {16.67, 12.25, -2.672};
  for (int i = 0; i < 3; ++i) {
    ExpectPrinted(q.inputs[2 - i][0], mu_p[i], "mu_p");
    ExpectPrinted(qp.inputs[2 - i][0], mu_pp[i], "mu'_p");
  }
}

TEST(StateTransfer, ValidationRejectsBadShapesAndMetrics) {
  auto p = Problem(B(), 2, InverseKind::kWeighted);
  EXPECT_TRUE(ValidateStateTransfer(p).ok());
  auto bad = p;
  bad.x0 = Eigen::Vector3d::Zero();
  EXPECT_FALSE(ValidateStateTransfer(bad).ok());
  bad = p;
  bad.steps = 0;
  EXPECT_FALSE(ValidateStateTransfer(bad).ok());
  bad = p;
  bad.metric_input = -Eigen::MatrixXd::Identity(2, 2);
  EXPECT_FALSE(ValidateStateTransfer(bad).ok());
  bad = p;
  bad.metric_state = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_FALSE(ValidateStateTransfer(bad).ok());
  bad = p;
  bad.system.Ad(0, 0) = NAN;
  EXPECT_FALSE(ValidateStateTransfer(bad).ok());
}

}  // namespace
}  // namespace cairn::geometry

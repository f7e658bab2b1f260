#include "cairn/geometry/state_transfer.h"

#include <unsupported/Eigen/MatrixFunctions>

#include "cairn/geometry/generalized_inverse.h"
#include "cairn/geometry/polygon.h"

namespace cairn::geometry {

DiscreteSystem ZeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T) {
  const int n = static_cast<int>(A.rows()), p = static_cast<int>(B.cols());
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + p, n + p);
  M.topLeftCorner(n, n) = A * T;
  M.topRightCorner(n, p) = B * T;
  const Eigen::MatrixXd E = M.exp();
  return {E.topLeftCorner(n, n), E.topRightCorner(n, p)};
}

Status ValidateStateTransfer(const StateTransferProblem& pr) {
  const auto& Ad = pr.system.Ad;
  const auto& Bd = pr.system.Bd;
  const int n = static_cast<int>(Ad.rows());
  if (n == 0 || Ad.cols() != n) return Error{"Ad must be a non-empty square matrix"};
  if (Bd.rows() != n || Bd.cols() == 0)
    return Error{"Bd must have " + std::to_string(n) + " rows and at least one column"};
  if (!Ad.allFinite() || !Bd.allFinite()) return Error{"Ad and Bd must be finite"};
  if (pr.x0.size() != n || pr.xf.size() != n)
    return Error{"x0 and xf must have " + std::to_string(n) + " entries (the state size)"};
  if (!pr.x0.allFinite() || !pr.xf.allFinite()) return Error{"x0 and xf must be finite"};
  if (pr.steps < 1 || pr.steps > 1000) return Error{"steps must be in 1..1000, got " + std::to_string(pr.steps)};
  // Building P takes steps products of n x n by n x (n + p); its inverse is of the same order.
  const double work = double(pr.steps) * n * n * (n + double(Bd.cols()));
  if (work > kMaxStateTransferWork)
    return Error{"state transfer work, steps x n^2 x (n + inputs) = " + FullPrecision(work) + ", exceeds " +
           FullPrecision(kMaxStateTransferWork) + "; use fewer states, inputs or steps"};
  if (pr.metric_state)
    CAIRN_RETURN_IF_ERROR(ValidateMetric(*pr.metric_state, n, "metric_state"));
  if (pr.metric_input)
    CAIRN_RETURN_IF_ERROR(ValidateMetric(*pr.metric_input, static_cast<int>(Bd.cols()), "metric_input"));
  return Status();
}

StateTransferResult SolveStateTransfer(const StateTransferProblem& pr) {
  const auto& Ad = pr.system.Ad;
  const auto& Bd = pr.system.Bd;
  const int n = static_cast<int>(Ad.rows()), p = static_cast<int>(Bd.cols()), k = pr.steps;
  StateTransferResult out;
  out.P.resize(n, p * k);
  Eigen::MatrixXd AiB = Bd, Ak = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < k; ++i) {
    out.P.middleCols(i * p, p) = AiB;  // multiplies u(k1-1-i)
    AiB = Ad * AiB;
    Ak = Ad * Ak;
  }
  const Eigen::VectorXd y = pr.xf - Ak * pr.x0;  // eq. 13
  GeneralizedInverseResult g;
  if (pr.inverse == InverseKind::kPseudo) {
    g = PseudoInverse(out.P);
  } else {
    const Eigen::MatrixXd Mu = pr.metric_input.value_or(Eigen::MatrixXd::Identity(p, p));
    Eigen::MatrixXd Mmu = Eigen::MatrixXd::Zero(p * k, p * k);
    for (int i = 0; i < k; ++i) Mmu.block(i * p, i * p, p, p) = Mu;
    g = WeightedInverse(out.P, Mmu, pr.metric_state.value_or(Eigen::MatrixXd::Identity(n, n)));
  }
  out.rank = g.rank;
  const Eigen::VectorXd mu = g.inverse * y;
  out.inputs.resize(k);
  for (int i = 0; i < k; ++i) out.inputs[k - 1 - i] = mu.segment(i * p, p);
  Eigen::VectorXd x = pr.x0;
  for (int i = 0; i < k; ++i) x = Ad * x + Bd * out.inputs[i];
  out.x_final = x;
  return out;
}

}  // namespace cairn::geometry

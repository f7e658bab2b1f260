#pragma once
// Discrete-time state transfer with generalized inverses (Schwartz & Doty 1B/1 §3):
//   x(k1) - Ad^k x(k0) = P mu,  P = [Bd, Ad Bd, ..., Ad^(k-1) Bd],  mu = [u(k1-1); ...; u(k0)]
// (eqs. 8-13), solved with the pseudo-inverse (eq. 15) or the weighted generalized inverse
// P# = C# F# (eqs. 16-18) whose metrics make the answer invariant to units and frames.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::geometry {

struct DiscreteSystem {
  Eigen::MatrixXd Ad, Bd;
};

/// Zero-order-hold discretisation (1B/1 eqs. 23-24): Ad = e^{AT}, Bd = (∫0^T e^{Aτ} dτ) B,
/// computed as one exponential of the augmented matrix [[A, B], [0, 0]] T (Van Loan).
DiscreteSystem ZeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T);

enum class InverseKind { kWeighted, kPseudo };

struct StateTransferProblem {
  DiscreteSystem system;
  Eigen::VectorXd x0, xf;
  int steps = 1;
  std::optional<Eigen::MatrixXd> metric_state;  // Mx (n x n), identity when absent
  std::optional<Eigen::MatrixXd> metric_input;  // Mu (p x p), per step; identity when absent
  InverseKind inverse = InverseKind::kWeighted;
};

struct StateTransferResult {
  std::vector<Eigen::VectorXd> inputs;  // u(k0), ..., u(k1-1): time order
  Eigen::MatrixXd P;                    // controllability matrix of the horizon
  int rank = 0;
  Eigen::VectorXd x_final;              // the state the inputs actually reach
};

/// Bound on steps x n^2 x (n + inputs), the order of the work of one solve (about 2 s here).
inline constexpr double kMaxStateTransferWork = 2e9;

/// Ok if sizes, finiteness, step count (1..1000), the work bound and metrics are valid.
Status ValidateStateTransfer(const StateTransferProblem& problem);

/// Requires a valid problem (see ValidateStateTransfer).
StateTransferResult SolveStateTransfer(const StateTransferProblem& problem);

}  // namespace cairn::geometry

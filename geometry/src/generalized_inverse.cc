#include "cairn/geometry/generalized_inverse.h"

#include <Eigen/Dense>

namespace cairn::geometry {
namespace {

// J = F C with F (m x r) full column rank and C (r x n) full row rank, from J P = Q R.
int FullRankFactorization(const Eigen::MatrixXd& J, double tol, Eigen::MatrixXd* F,
                          Eigen::MatrixXd* C) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(J);
  qr.setThreshold(tol);
  const int r = static_cast<int>(qr.rank());
  const Eigen::MatrixXd Q = qr.householderQ();
  const Eigen::MatrixXd R = qr.matrixR().topRows(r).template triangularView<Eigen::Upper>();
  *F = Q.leftCols(r);
  *C = R * qr.colsPermutation().transpose();
  return r;
}

}  // namespace

Status ValidateMetric(const Eigen::MatrixXd& M, int size, const std::string& name) {
  if (M.rows() != size || M.cols() != size)
    return Error{name + " must be " + std::to_string(size) + "x" + std::to_string(size) + ", got " +
           std::to_string(M.rows()) + "x" + std::to_string(M.cols())};
  if (!M.allFinite()) return Error{name + " is not finite"};
  const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return Error{name + " is not symmetric"};
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) return Error{name + " is not positive definite"};
  return Status();
}

GeneralizedInverseResult PseudoInverse(const Eigen::MatrixXd& J, double tol) {
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(J);
  cod.setThreshold(tol);
  return {cod.pseudoInverse(), static_cast<int>(cod.rank())};
}

GeneralizedInverseResult WeightedInverse(const Eigen::MatrixXd& J, const Eigen::MatrixXd& Mq,
                                         const Eigen::MatrixXd& Mv, double tol) {
  GeneralizedInverseResult out;
  Eigen::MatrixXd F, C;
  out.rank = FullRankFactorization(J, tol, &F, &C);
  if (out.rank == 0) {
    out.inverse = Eigen::MatrixXd::Zero(J.cols(), J.rows());
    return out;
  }
  const Eigen::MatrixXd Mq_inv_Ct = Mq.llt().solve(C.transpose());          // Mq^-1 C^T
  const Eigen::MatrixXd left = Mq_inv_Ct * (C * Mq_inv_Ct).inverse();       // Mq^-1 C^T (C Mq^-1 C^T)^-1
  const Eigen::MatrixXd right = (F.transpose() * Mv * F).inverse() * F.transpose() * Mv;
  out.inverse = left * right;
  return out;
}

}  // namespace cairn::geometry

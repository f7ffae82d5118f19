// Eq. (11a) of the formation-keeping paper, Q^C = M^1/2 (A M^-1/2)^+ (b - A a), with a
// dynamic-size SVD pseudo-inverse: the textbook form the closed form is checked and
// benchmarked against. Test and benchmark code only (it allocates).
#pragma once

#include <Eigen/Dense>

namespace fsw::test {

inline Eigen::VectorXd udwadia_kalaba_pinv(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                           const Eigen::MatrixXd& M, const Eigen::VectorXd& a) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
  const Eigen::MatrixXd m_half = es.operatorSqrt();
  const Eigen::MatrixXd m_inv_half = es.operatorInverseSqrt();
  const Eigen::MatrixXd B = A * m_inv_half;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const double tol = 1e-12 * sv(0);
  Eigen::VectorXd sv_inv = Eigen::VectorXd::Zero(sv.size());
  for (Eigen::Index i = 0; i < sv.size(); ++i) {
    if (sv(i) > tol) {
      sv_inv(i) = 1.0 / sv(i);
    }
  }
  const Eigen::MatrixXd B_pinv = svd.matrixV() * sv_inv.asDiagonal() * svd.matrixU().transpose();
  return m_half * B_pinv * (b - A * a);
}

}  // namespace fsw::test

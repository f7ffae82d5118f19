// Inverse of a small symmetric positive-definite matrix by Cholesky, with a singularity check
// instead of a silent NaN. Fixed sizes only: no heap.
#pragma once

#include <Eigen/Cholesky>

#include "gnc/common/types.hpp"

namespace fsw::gnc {

// The matrix is first scaled to unit diagonal (S A S, S = diag(a_ii^-1/2)) so that the test
// sees only its intrinsic conditioning, not the units of its rows (metres of line of sight vs
// quaternion norm). Rejected when the scaled Cholesky factor's diagonal spans more than 1e7
// (condition number above ~1e14, beyond which the inverse has lost most of its digits).
template <int N>
bool spd_inverse(const Mat<N, N>& a, Mat<N, N>* inv) {
  const Vec<N> diag = a.diagonal();
  if (!(diag.minCoeff() > 0.0) || !a.allFinite()) {
    return false;
  }
  const Vec<N> s = diag.cwiseSqrt().cwiseInverse();
  const Mat<N, N> scaled = s.asDiagonal() * a * s.asDiagonal();
  const Eigen::LLT<Mat<N, N>> llt(scaled);
  if (llt.info() != Eigen::Success) {
    return false;
  }
  const Vec<N> d = llt.matrixLLT().diagonal();
  if (!(d.minCoeff() > 1e-7 * d.maxCoeff())) {
    return false;
  }
  *inv = s.asDiagonal() * llt.solve(Mat<N, N>::Identity()) * s.asDiagonal();
  return true;
}

}  // namespace fsw::gnc

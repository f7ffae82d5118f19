// Input validation helpers: every GNC entry point rejects NaN/Inf before computing.
#pragma once

#include <Eigen/Core>

namespace fsw::gnc {

template <typename Derived>
constexpr bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

inline bool all_finite(double v) { return v - v == 0.0; }

}  // namespace fsw::gnc

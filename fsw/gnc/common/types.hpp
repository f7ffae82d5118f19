// Fixed-size linear-algebra types shared by every GNC module (sizes known at compile time,
// so no Eigen object in the GNC library ever touches the heap).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace fsw::gnc {

using Vec2 = Eigen::Matrix<double, 2, 1>;
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat2 = Eigen::Matrix<double, 2, 2>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat43 = Eigen::Matrix<double, 4, 3>;
using Row3 = Eigen::Matrix<double, 1, 3>;
using Row4 = Eigen::Matrix<double, 1, 4>;

template <int R, int C>
using Mat = Eigen::Matrix<double, R, C>;
template <int N>
using Vec = Eigen::Matrix<double, N, 1>;

}  // namespace fsw::gnc

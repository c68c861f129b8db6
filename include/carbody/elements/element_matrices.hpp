#pragma once
/// Local element matrices returned by every stateless element kernel.
/// DOF order: node by node, per node UX UY UZ RX RY RZ in GLOBAL axes [m, rad]; so an N-node
/// element has 6N rows. Kernels never see equation numbers (the DofMap owns those).
#include <carbody/core/rigid_offset.hpp>
#include <carbody/core/types.hpp>
#include <carbody/model/section.hpp>

namespace carbody {

template <int NodeCount>
struct ElementMatrices {
  static constexpr int kSize = kDofsPerNode * NodeCount;
  using Matrix = Eigen::Matrix<double, kSize, kSize>;
  Matrix K = Matrix::Zero();  ///< stiffness [N/m, N, N·m/rad]
  Matrix M = Matrix::Zero();  ///< mass [kg, kg·m, kg·m²]
};

}  // namespace carbody

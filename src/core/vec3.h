// 3-vector type used throughout the toolkit (Eigen; a plain 3-double layout, no
// alignment requirement, so std::vector<Vec3> is a contiguous N x 3 array).
#pragma once
#include <Eigen/Core>

namespace pack {
using Vec3 = Eigen::Vector3d;
}  // namespace pack

// The one place fsw/ and hal/ include Eigen. Fixed-size types only (EIGEN_NO_MALLOC is set by
// the build). Eigen's geometry module is used for quaternion/matrix algebra; its transcendental
// helpers (AngleAxis, slerp, eulerAngles) call libm and are not used on board.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lfe {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
// Hamilton quaternion. Eigen stores [x, y, z, w] and its 4-argument constructor takes (w, x, y, z):
// convert to and from the wire order only through math/rotation.hpp (toEigen / toWire).
using Quat = Eigen::Quaterniond;
}  // namespace lfe

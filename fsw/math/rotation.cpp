#include "math/rotation.hpp"

#include <cmath>

#include "math/trig.hpp"
#include "common/portability.hpp"

namespace lfe::math {

void datumAngles(const Mat3& R, double angles_rad[3]) {
  // R = Rz(psi) Rx(phi) Ry(theta):
  //   R01 = -sin(psi) cos(phi), R11 = cos(psi) cos(phi), R21 = sin(phi),
  //   R20 = -cos(phi) sin(theta), R22 = cos(phi) cos(theta).
  angles_rad[0] = arcTan2(-R(0, 1), R(1, 1));
  angles_rad[1] = arcTan2(R(2, 1), std::sqrt(R(0, 1) * R(0, 1) + R(1, 1) * R(1, 1)));
  angles_rad[2] = arcTan2(-R(2, 0), R(2, 2));
}

double angleBetween(const Quat& a, const Quat& b) {
  const Quat d = a.conjugate() * b;
  const double s = std::sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
  return 2.0 * arcTan2(s, d.w() < 0.0 ? -d.w() : d.w());
}

}  // namespace lfe::math

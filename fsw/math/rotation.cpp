#include "math/rotation.hpp"

#include <cmath>

#include "math/trig.hpp"
#include "common/poison.hpp"

namespace lfe::math {

Quat datumRotation(const double angles_rad[3]) {
  // Half-angle sines and cosines of the three elementary rotations.
  double sz, cz, sx, cx, sy, cy;
  sinCosSmall(0.5 * angles_rad[0], sz, cz);  // yaw about z
  sinCosSmall(0.5 * angles_rad[1], sx, cx);  // roll about x
  sinCosSmall(0.5 * angles_rad[2], sy, cy);  // pitch about y
  // p = qz(yaw) * qx(roll), written out (each factor has two non-zero components).
  const double pw = cz * cx, px = cz * sx, py = sz * sx, pz = cx * sz;
  // q = p * qy(pitch).
  return Quat(pw * cy - py * sy, px * cy - pz * sy, pw * sy + py * cy, pz * cy + px * sy);
}

void datumAngles(const Mat3& R, double angles_rad[3]) {
  // R = Rz(psi) Rx(phi) Ry(theta):
  //   R01 = -sin(psi) cos(phi), R11 = cos(psi) cos(phi), R21 = sin(phi),
  //   R20 = -cos(phi) sin(theta), R22 = cos(phi) cos(theta).
  angles_rad[0] = arcTan2(-R(0, 1), R(1, 1));
  angles_rad[1] = arcTan2(R(2, 1), std::sqrt(R(0, 1) * R(0, 1) + R(1, 1) * R(1, 1)));
  angles_rad[2] = arcTan2(-R(2, 0), R(2, 2));
}

Quat applyDatumCorrection(const Quat& q_j2000_from_source, const double angles_rad[3]) {
  return q_j2000_from_source * datumRotation(angles_rad).conjugate();
}

double angleBetween(const Quat& a, const Quat& b) {
  const Quat d = a.conjugate() * b;
  const double s = std::sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
  return 2.0 * arcTan2(s, d.w() < 0.0 ? -d.w() : d.w());
}

}  // namespace lfe::math

#include "geometry/geometry.hpp"


#include "codec/cuc.hpp"

namespace lfe::sim {

Quat rotationVector(const Vec3& theta_rad) {
  const double a = theta_rad.norm();
  if (a == 0.0) {
    return Quat::Identity();
  }
  return Quat(Eigen::AngleAxisd(a, theta_rad / a));
}

Quat nadirAttitude(const Vec3& r, const Vec3& v) {
  const Vec3 z = -r.normalized();
  const Vec3 x = v.normalized();
  const Vec3 y = z.cross(x).normalized();
  Mat3 R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return Quat(R).normalized();
}

double wireTime(double t_s) {
  uint32_t coarse = 0, fine = 0;
  hal::secondsToCuc(t_s, coarse, fine);
  return hal::cucToSeconds(coarse, fine);
}

}  // namespace lfe::sim

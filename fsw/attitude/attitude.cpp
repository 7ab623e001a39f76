#include "attitude/attitude.hpp"

#include <cmath>

#include "math/trig.hpp"
#include "common/poison.hpp"

namespace lfe {
namespace {

// Below this |b1 +- b2|^2 the pair is treated as degenerate (about 0.06 deg from (anti)parallel).
constexpr double kMinBasisNorm2 = 1e-6;

// Orthonormal pair basis as rows: u = (b1+b2)/|.|, v = (b1-b2)/|.|, w = u x v. For unit b1, b2 the
// sum and difference are orthogonal, so no re-orthogonalisation is needed. Also returns the
// inter-boresight angle 2 atan2(|b1-b2|, |b1+b2|) (accurate near 0 and pi, unlike acos).
bool basisRows(const Vec3& b1, const Vec3& b2, Mat3& rows, double& angle_rad) {
  const Vec3 s = b1 + b2;
  const Vec3 d = b1 - b2;
  const double ns2 = s.squaredNorm();
  const double nd2 = d.squaredNorm();
  if (!(ns2 > kMinBasisNorm2) || !(nd2 > kMinBasisNorm2)) {
    return false;
  }
  const double ns = std::sqrt(ns2);
  const double nd = std::sqrt(nd2);
  const Vec3 u = s / ns;
  const Vec3 v = d / nd;
  rows.row(0) = u.transpose();
  rows.row(1) = v.transpose();
  rows.row(2) = u.cross(v).transpose();
  angle_rad = 2.0 * math::arcTan2(nd, ns);
  return true;
}

}  // namespace

bool makePairGeometry(const Vec3& b1_body, const Vec3& b2_body, PairGeometry& out) {
  Mat3 rows;
  double angle = 0.0;
  if (!basisRows(b1_body.normalized(), b2_body.normalized(), rows, angle)) {
    return false;
  }
  out.basis_body_T = rows;  // rows of [u v w]^T are u, v, w
  out.nominal_angle_rad = angle;
  return true;
}

bool pairAttitude(const Vec3& b1_j2000, const Vec3& b2_j2000, const PairGeometry& geometry,
                  PairAttitude& out) {
  Mat3 rows_j2000;
  double angle = 0.0;
  if (!basisRows(b1_j2000, b2_j2000, rows_j2000, angle)) {
    return false;
  }
  // R_j2000_from_pair maps the body-frame basis onto the measured one:
  //   R [u v w]_body = [u v w]_j2000  =>  R = [u v w]_j2000 [u v w]_body^T.
  const Mat3 R_j2000_from_pair = rows_j2000.transpose() * geometry.basis_body_T;
  out.q_j2000_from_pair = Quat(R_j2000_from_pair);
  out.q_j2000_from_pair.normalize();
  out.angle_rad = angle;
  return true;
}

Quat fuseAttitudes(const Quat* q, int n) {
  Eigen::Vector4d sum = q[0].coeffs();
  for (int i = 1; i < n && i < 8; ++i) {
    const double dot = q[0].coeffs().dot(q[i].coeffs());
    sum += (dot < 0.0 ? -1.0 : 1.0) * q[i].coeffs();
  }
  Quat out;
  out.coeffs() = sum / sum.norm();
  return out;
}

}  // namespace lfe

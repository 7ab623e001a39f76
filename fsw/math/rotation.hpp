// Rotation helpers: the ONE wire <-> Eigen quaternion conversion point, and the datum rotation
// in the ICD's yaw/roll/pitch order (docs/icd/README.md, section Rotations).
//
// Conventions (docs/icd/README.md): Hamilton quaternions, scalar first on the wire.
// q_a_from_b maps b-frame vectors into frame a: v_a = q_a_from_b * v_b * conj(q_a_from_b).
// Compositions read right to left: q_a_from_c = q_a_from_b * q_b_from_c.
//
// Datum angles (psi yaw about z, phi roll about x, theta pitch about y), active rotations:
//   R_target_from_source = Rz(psi) Rx(phi) Ry(theta)
// so for small angles R ~ I + [(phi, theta, psi)]x. Requirement IDs: docs/design/math.md (ROT-xxx).
#pragma once

#include <cmath>

#include "common/eigen.hpp"
#include "common/types.hpp"
#include "math/trig.hpp"

namespace lfe::math {

// Wire (w, x, y, z) -> Eigen. No normalisation here: callers decide.
inline Quat toEigen(const WireQuat& q) { return Quat(q.w, q.x, q.y, q.z); }
inline WireQuat toWire(const Quat& q) { return WireQuat{q.w(), q.x(), q.y(), q.z()}; }

// q / |q| by one square root and one division (the one normalisation of the cycle's quaternions).
inline Quat normalised(const Quat& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double inv = 1.0 / std::sqrt(w * w + x * x + y * y + z * z);
  return Quat(w * inv, x * inv, y * inv, z * inv);
}

// Datum angles whose magnitudes sum to at most this [rad] take the short half-angle series
// (ROT-008): the models' corrections are tens of arcseconds (the paper's largest, 40" = 1.9e-4
// rad), so a flight table's three angles lie well inside it; larger angles take sinCosSmall.
constexpr double kTinyDatumAngle_rad = 1.0e-3;

// True when the short series applies: one compare on the sum of the magnitudes (false for NaN).
inline bool isTinyDatum(double yaw, double roll, double pitch) {
  return std::fabs(yaw) + std::fabs(roll) + std::fabs(pitch) <= kTinyDatumAngle_rad;
}

// Sines and cosines of the three half-angles of a datum rotation.
struct HalfAngles {
  double sz, cz;  // yaw / 2 (about z)
  double sx, cx;  // roll / 2 (about x)
  double sy, cy;  // pitch / 2 (about y)
};

// sin(a/2), cos(a/2) by the short series of ROT-008: sin(a/2) = a (1/2 - a^2/48),
// cos(a/2) = 1 + a^2 (-1/8 + a^2/384); the first omitted terms, a^5/3840 and a^6/46080, are below
// 2.7e-19 and 2.2e-23 at 1e-3 rad.
inline void tinyHalfAngle(double a, double& s, double& c) {
  const double z = a * a;
  s = a * (0.5 + z * (-1.0 / 48.0));
  c = 1.0 + z * (-0.125 + z * (1.0 / 384.0));
}

// The half-angle sines and cosines for datum angles [yaw, roll, pitch] in rad: the short series
// when isTinyDatum holds (the per-cycle case), otherwise sinCosSmall of each half-angle (which
// falls back to sinCos beyond kSmallAngleMax_rad): any angle.
inline HalfAngles datumHalfAngles(const double angles_rad[3]) {
  const double yaw = angles_rad[0], roll = angles_rad[1], pitch = angles_rad[2];
  HalfAngles h;  // every field set below
  if (isTinyDatum(yaw, roll, pitch)) {
    tinyHalfAngle(yaw, h.sz, h.cz);
    tinyHalfAngle(roll, h.sx, h.cx);
    tinyHalfAngle(pitch, h.sy, h.cy);
  } else {
    sinCosSmall(0.5 * yaw, h.sz, h.cz);
    sinCosSmall(0.5 * roll, h.sx, h.cx);
    sinCosSmall(0.5 * pitch, h.sy, h.cy);
  }
  return h;
}

// q_target_from_source for datum angles [yaw, roll, pitch] in rad: qz(yaw) qx(roll) qy(pitch),
// written out (each factor has two non-zero components).
inline Quat datumRotation(const double angles_rad[3]) {
  const HalfAngles h = datumHalfAngles(angles_rad);
  // p = qz(yaw) * qx(roll).
  const double pw = h.cz * h.cx, px = h.cz * h.sx, py = h.sz * h.sx, pz = h.cx * h.sz;
  // q = p * qy(pitch).
  return Quat(pw * h.cy - py * h.sy, px * h.cy - pz * h.sy, pw * h.sy + py * h.cy,
              pz * h.cy + px * h.sy);
}

// Inverse of datumRotation for R_target_from_source (any angle; pitch/yaw via atan2, roll via
// atan2(R21, sqrt(R01^2 + R11^2)) so that |roll| <= pi/2). Ground code uses this to form the
// series Delta_source->target (the paper's section 2.2: R = (R_target)^T R_source).
void datumAngles(const Mat3& R_target_from_source, double angles_rad[3]);

// q_j2000_from_target = q_j2000_from_source * conj(q_target_from_source(angles)) (ROT-005).
// With R = qz qx qy, conj(R) = conj(qy) conj(qx) conj(qz): the source attitude is turned back by
// pitch, then roll, then yaw. Each turn q * (c - s e_k), e_k the unit quaternion of axis k, has a
// factor with two non-zero components, so it is written out: 8 products and 4 sums per turn
// instead of forming datumRotation and a full product (ROT-010).
inline Quat applyDatumCorrection(const Quat& q_j2000_from_source, const double angles_rad[3]) {
  const HalfAngles h = datumHalfAngles(angles_rad);
  double w = q_j2000_from_source.w(), x = q_j2000_from_source.x();
  double y = q_j2000_from_source.y(), z = q_j2000_from_source.z();
  // Pitch: q * (cy - sy j).
  double nw = w * h.cy + y * h.sy, nx = x * h.cy + z * h.sy;
  double ny = y * h.cy - w * h.sy, nz = z * h.cy - x * h.sy;
  // Roll: q * (cx - sx i).
  w = nw * h.cx + nx * h.sx, x = nx * h.cx - nw * h.sx;
  y = ny * h.cx - nz * h.sx, z = nz * h.cx + ny * h.sx;
  // Yaw: q * (cz - sz k).
  nw = w * h.cz + z * h.sz, nx = x * h.cz - y * h.sz;
  ny = y * h.cz + x * h.sz, nz = z * h.cz - w * h.sz;
  return Quat(nw, nx, ny, nz);
}

// Boresight (+Z of the sensor frame) expressed in the frame q maps into: the third column of R(q).
// q must be unit.
inline Vec3 boresightOf(const Quat& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  return Vec3(2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y));
}

// The same boresight for any non-zero q, unit or not: the third column of R(q / |q|), i.e. of
// R(q) / |q|^2, from the homogeneous form ((2 (xz + wy), 2 (yz - wx), w^2 - x^2 - y^2 + z^2) / |q|^2),
// so that an interpolated quaternion needs no normalisation (no square root) before it (ROT-009).
inline Vec3 boresightOfScaled(const Quat& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double wz2 = w * w + z * z, xy2 = x * x + y * y;
  const double inv = 1.0 / (wz2 + xy2);
  const double inv2 = 2.0 * inv;
  return Vec3((x * z + w * y) * inv2, (y * z - w * x) * inv2, (wz2 - xy2) * inv);
}

// Rotation angle [rad] between two unit quaternions (0..pi), via atan2 (no acos: accurate at 0).
double angleBetween(const Quat& a, const Quat& b);

}  // namespace lfe::math

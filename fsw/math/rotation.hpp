// Rotation helpers: the ONE wire <-> Eigen quaternion conversion point, and the datum rotation
// in the ICD's yaw/roll/pitch order (docs/icd/README.md, section Rotations).
//
// Conventions (BRIEF.md): Hamilton quaternions, scalar first on the wire. q_a_from_b maps b-frame
// vectors into frame a: v_a = q_a_from_b * v_b * conj(q_a_from_b). Compositions read right to
// left: q_a_from_c = q_a_from_b * q_b_from_c.
//
// Datum angles (psi yaw about z, phi roll about x, theta pitch about y), active rotations:
//   R_target_from_source = Rz(psi) Rx(phi) Ry(theta)
// so for small angles R ~ I + [(phi, theta, psi)]x. Requirement IDs: docs/design/math.md (ROT-xxx).
#pragma once

#include "common/eigen.hpp"
#include "common/hot.hpp"
#include "common/types.hpp"
#include <cmath>

#include "math/trig.hpp"

namespace lfe::math {

// Wire (w, x, y, z) -> Eigen. No normalisation here: callers decide.
inline Quat toEigen(const WireQuat& q) { return Quat(q.w, q.x, q.y, q.z); }
inline WireQuat toWire(const Quat& q) { return WireQuat{q.w(), q.x(), q.y(), q.z()}; }

// Datum angles whose magnitudes sum to at most this [rad] take datumRotation's short series
// (ROT-008): the models' corrections are tens of arcseconds (the seed's largest, 40" = 1.9e-4 rad),
// so a flight table's three angles lie well inside it; larger angles take the general path.
constexpr double kTinyDatumAngle_rad = 1.0e-3;

// q_target_from_source for datum angles [yaw, roll, pitch] in rad. Three paths, by magnitude:
// - |yaw| + |roll| + |pitch| <= kTinyDatumAngle_rad (the per-cycle case; so each is within it): the half-angle sines and cosines
//   from the full angle a by the short series sin(a/2) = a (1/2 - a^2/48) and
//   cos(a/2) = 1 + a^2 (-1/8 + a^2/384); the first omitted terms, a^5/3840 and a^6/46080, are
//   below 2.7e-19 and 2.2e-23 at 1e-3 rad (ROT-008; docs/design/math.md);
// - all half-angles within kSmallAngleMax_rad (a valid table bounds every angle to 1 degree,
//   table.hpp kMaxAxisSumArcsec, so its half-angles stay below 0.0088 rad): sinCosSmall's
//   polynomials, bit-identical to sinCosSmall but for the sign of a zero (ROT-007);
// - otherwise sinCosSmall of each half-angle (which falls back to sinCos): any angle.
// Yaw and roll are the two lanes of a GCC vector (lane-wise IEEE: SSE2 on x86-64, the same scalar
// operations in the same order elsewhere), pitch a scalar. Inline: up to four run every cycle.
typedef double Lanes2 __attribute__((vector_size(16)));
typedef long long LaneIndex2 __attribute__((vector_size(16)));

// A quaternion on two vector lanes in Eigen's storage order: (x, y), (z, w).
struct QuatLanes {
  Lanes2 xy, zw;
};
__attribute__((always_inline)) inline QuatLanes lanesOf(const Quat& q) {
  return QuatLanes{Lanes2{q.x(), q.y()}, Lanes2{q.z(), q.w()}};
}
__attribute__((always_inline)) inline Quat quatOf(const QuatLanes& l) {
  return Quat(l.zw[1], l.xy[0], l.xy[1], l.zw[0]);
}

// True when datumRotation takes the short series (ROT-008): one compare for the three angles, the
// sum of their magnitudes (false for NaN).
inline bool isTinyDatum(double yaw, double roll, double pitch) {
  return std::fabs(yaw) + std::fabs(roll) + std::fabs(pitch) <= kTinyDatumAngle_rad;
}

// The short series of ROT-008: the half-angle sines and cosines of yaw (z), roll (x) and pitch
// (y), for angles that pass isTinyDatum. Yaw and roll on the two lanes, pitch a scalar.
LFE_HOT_INLINE void tinyHalfAngles(double yaw, double roll, double pitch, double& sz, double& cz,
                                   double& sx, double& cx, double& sy, double& cy) {
  static constexpr Lanes2 kS0 = {0.5, 0.5}, kS1 = {-1.0 / 48.0, -1.0 / 48.0};
  static constexpr Lanes2 kC0 = {1.0, 1.0}, kC1 = {-0.125, -0.125}, kC2 = {1.0 / 384.0, 1.0 / 384.0};
  const Lanes2 a = {yaw, roll};
  const Lanes2 z = a * a;
  const Lanes2 s = a * (kS0 + z * kS1);
  const Lanes2 c = kC0 + z * (kC1 + z * kC2);
  const double zy = pitch * pitch;
  sy = pitch * (0.5 + zy * (-1.0 / 48.0));
  cy = 1.0 + zy * (-0.125 + zy * (1.0 / 384.0));
  sz = s[0], sx = s[1];
  cz = c[0], cx = c[1];
}

LFE_HOT_INLINE Quat datumRotation(const double angles_rad[3]) {
  const double yaw = angles_rad[0], roll = angles_rad[1], pitch = angles_rad[2];
  double sz, cz, sx, cx, sy, cy;  // half-angle sines and cosines: yaw (z), roll (x), pitch (y)
  // One compare for the three: the sum of the magnitudes (false for NaN).
  if (isTinyDatum(yaw, roll, pitch)) {
    tinyHalfAngles(yaw, roll, pitch, sz, cz, sx, cx, sy, cy);
  } else {
    const double hz = 0.5 * yaw, hx = 0.5 * roll, hy = 0.5 * pitch;
    if (std::fabs(hz) <= kSmallAngleMax_rad && std::fabs(hx) <= kSmallAngleMax_rad &&
        std::fabs(hy) <= kSmallAngleMax_rad) {
      // sinCosSmall's polynomials. The coefficients as vector constants (one 16-byte load or
      // memory operand each, instead of a scalar load and a broadcast per use); the same values,
      // so the same bits.
      static constexpr Lanes2 kS3 = {-1.0 / 5040.0, -1.0 / 5040.0}, kS2 = {1.0 / 120.0, 1.0 / 120.0},
                              kS1 = {-1.0 / 6.0, -1.0 / 6.0};
      static constexpr Lanes2 kC4 = {1.0 / 40320.0, 1.0 / 40320.0}, kC3 = {-1.0 / 720.0, -1.0 / 720.0},
                              kC2 = {1.0 / 24.0, 1.0 / 24.0}, kC1 = {-0.5, -0.5}, kC0 = {1.0, 1.0};
      const Lanes2 x = {hz, hx};
      const Lanes2 z = x * x;
      const Lanes2 s = x + x * (z * (kS1 + z * (kS2 + z * kS3)));
      const Lanes2 c = kC0 + z * (kC1 + z * (kC2 + z * (kC3 + z * kC4)));
      const double zy = hy * hy;
      sy = hy + hy * (zy * (-1.0 / 6.0 + zy * (1.0 / 120.0 + zy * (-1.0 / 5040.0))));
      cy = 1.0 + zy * (-0.5 + zy * (1.0 / 24.0 + zy * (-1.0 / 720.0 + zy * (1.0 / 40320.0))));
      sz = s[0], sx = s[1];
      cz = c[0], cx = c[1];
    } else {
      sinCosSmall(hz, sz, cz);
      sinCosSmall(hx, sx, cx);
      sinCosSmall(hy, sy, cy);
    }
  }
  // p = qz(yaw) * qx(roll), written out (each factor has two non-zero components).
  const double pw = cz * cx, px = cz * sx, py = sz * sx, pz = cx * sz;
  // q = p * qy(pitch).
  return Quat(pw * cy - py * sy, px * cy - pz * sy, pw * sy + py * cy, pz * cy + px * sy);
}

// Inverse of datumRotation for R_target_from_source (any angle; pitch/yaw via atan2, roll via
// atan2(R21, sqrt(R01^2 + R11^2)) so that |roll| <= pi/2). Ground code uses this to form the
// series Delta_source->target (seed 2.2: R = (R_target)^T R_source).
void datumAngles(const Mat3& R_target_from_source, double angles_rad[3]);

// q_j2000_from_target = q_j2000_from_source * conj(q_target_from_source(angles)) (ROT-005).
// With R = qz qx qy, conj(R) = conj(qy) conj(qx) conj(qz): the source attitude is turned back by
// pitch, then roll, then yaw. For the per-cycle angles (isTinyDatum) each turn q * (c - s e_k),
// e_k the unit quaternion of axis k, is written out on the two lanes (x, y), (z, w) of Eigen's
// storage order (no quaternion product, no datumRotation):
//   pitch (y): (x, y) c + (z, w) (s, -s),  (z, w) c - (x, y) (s, -s)
//   roll  (x): (x, y) c - (w, z) s,        (z, w) c + (y, x) s
//   yaw   (z): (x, y) c + (y, x) (-s, s),  (z, w) c + (w, z) (-s, s)
// 12 lane products and 6 lane sums instead of datumRotation's 16 and 4 and the product's 16 and 12
// (ROT-010: within a few ulp of the product form, docs/design/math.md): applyTinyDatumCorrection,
// for angles known to pass isTinyDatum (the caller's precondition; the cycle knows it per datum set
// from the table, model/fourier.hpp angleBoundRad, CMP-014). Larger angles take datumRotation and Eigen's product
// written out (term for term in Eigen's order, signs of the
// conjugate moved into the operations, so bit for bit Eigen's q * conj(d)).
LFE_HOT_INLINE Quat applyTinyDatumCorrection(const Quat& q_j2000_from_source,
                                             const double angles_rad[3]) {
  const double yaw = angles_rad[0], roll = angles_rad[1], pitch = angles_rad[2];
  double sz, cz, sx, cx, sy, cy;
  tinyHalfAngles(yaw, roll, pitch, sz, cz, sx, cx, sy, cy);
  const LaneIndex2 swap = {1, 0};
  QuatLanes q = lanesOf(q_j2000_from_source);
  {
    const Lanes2 c = {cy, cy}, s = {sy, -sy};
    const Lanes2 nxy = q.xy * c + q.zw * s;
    q.zw = q.zw * c - q.xy * s;
    q.xy = nxy;
  }
  {
    const Lanes2 c = {cx, cx}, s = {sx, sx};
    const Lanes2 nxy = q.xy * c - __builtin_shuffle(q.zw, swap) * s;
    q.zw = q.zw * c + __builtin_shuffle(q.xy, swap) * s;
    q.xy = nxy;
  }
  {
    const Lanes2 c = {cz, cz}, s = {-sz, sz};
    q.xy = q.xy * c + __builtin_shuffle(q.xy, swap) * s;
    q.zw = q.zw * c + __builtin_shuffle(q.zw, swap) * s;
  }
  return quatOf(q);
}

// The same for any angles: the tiny path when isTinyDatum holds, otherwise the general one.
LFE_HOT_INLINE Quat applyDatumCorrection(const Quat& q_j2000_from_source,
                                         const double angles_rad[3]) {
  if (isTinyDatum(angles_rad[0], angles_rad[1], angles_rad[2])) {
    return applyTinyDatumCorrection(q_j2000_from_source, angles_rad);
  }
  const Quat d = datumRotation(angles_rad);
  const double aw = q_j2000_from_source.w(), ax = q_j2000_from_source.x();
  const double ay = q_j2000_from_source.y(), az = q_j2000_from_source.z();
  const double dw = d.w(), dx = d.x(), dy = d.y(), dz = d.z();
  // Eigen's a * b with b = (dw, -dx, -dy, -dz), the signs moved into the operations (exact:
  // p - (-q) = p + q, -p + q = q - p, a (-b) = -(a b)), so the terms round as Eigen's do.
  return Quat(((aw * dw + ax * dx) + ay * dy) + az * dz, ((ax * dw - aw * dx) - ay * dz) + az * dy,
              ((ay * dw - aw * dy) - az * dx) + ax * dz, ((az * dw - aw * dz) - ax * dy) + ay * dx);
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

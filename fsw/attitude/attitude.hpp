// Attitude from star-tracker heads: single head, dual-boresight pair, inter-boresight monitor.
// Requirement IDs: docs/design/attitude.md (ATT-xxx).
//
// Frames: J2000 (inertial), body (x along track, y cross track, z nadir), sensor X (boresight +Z).
// A pair's "virtual body frame" (Wang et al.'s AB, AC, BC datum) is the body frame as two heads'
// boresights define it; with the nominal installation and no deformation it equals the body frame.
#pragma once

#include <cmath>

#include "common/eigen.hpp"
#include "common/types.hpp"
#include "math/rotation.hpp"
#include "math/trig.hpp"

namespace lfe {

// Constant geometry of one pair, derived once from the nominal installations.
// The pair basis is u ~ b1 + b2, v ~ b1 - b2, w = u x v (orthonormal for unit b1, b2).
struct PairGeometry {
  Quat q_basis_from_body;    // conj of the nominal basis [u v w] in body
  double sum_norm;           // |b1 + b2| of the nominal boresights
  double diff_norm;          // |b1 - b2| of the nominal boresights
  double nominal_angle_rad;  // nominal inter-boresight angle = 2 atan2(diff_norm, sum_norm)
};

// The two-vector basis and its quaternion: here because pairAttitude (below) is inline; also used
// by makePairGeometry (attitude.cpp) for the nominal basis.
namespace detail {

// Below this |b1 +- b2|^2 the pair is treated as degenerate (about 0.06 deg from (anti)parallel).
constexpr double kMinBasisNorm2 = 1e-6;

// The pair basis from unit boresights: u = (b1+b2)/|.|, v = (b1-b2)/|.|, w = u x v. For unit b1, b2
// the sum and difference are orthogonal, so no re-orthogonalisation is needed.
struct Basis {
  double u[3], v[3], w[3];
  double sum_norm, diff_norm;
};

inline bool makeBasis(const Vec3& b1, const Vec3& b2, Basis& out) {
  const double s0 = b1.x() + b2.x(), s1 = b1.y() + b2.y(), s2 = b1.z() + b2.z();
  const double d0 = b1.x() - b2.x(), d1 = b1.y() - b2.y(), d2 = b1.z() - b2.z();
  const double ns2 = s0 * s0 + s1 * s1 + s2 * s2;
  const double nd2 = d0 * d0 + d1 * d1 + d2 * d2;
  if (!(ns2 > kMinBasisNorm2) || !(nd2 > kMinBasisNorm2)) {
    return false;  // also NaN
  }
  out.sum_norm = std::sqrt(ns2);
  out.diff_norm = std::sqrt(nd2);
  const double is = 1.0 / out.sum_norm, id = 1.0 / out.diff_norm;
  out.u[0] = s0 * is, out.u[1] = s1 * is, out.u[2] = s2 * is;
  out.v[0] = d0 * id, out.v[1] = d1 * id, out.v[2] = d2 * id;
  out.w[0] = out.u[1] * out.v[2] - out.u[2] * out.v[1];
  out.w[1] = out.u[2] * out.v[0] - out.u[0] * out.v[2];
  out.w[2] = out.u[0] * out.v[1] - out.u[1] * out.v[0];
  return true;
}

// Quaternion of the rotation whose matrix has columns u, v, w (Shepperd: the largest of the four
// candidate squares is taken, so the square root never sees cancellation).
inline Quat quatOfBasis(const Basis& b) {
  const double r00 = b.u[0], r10 = b.u[1], r20 = b.u[2];
  const double r01 = b.v[0], r11 = b.v[1], r21 = b.v[2];
  const double r02 = b.w[0], r12 = b.w[1], r22 = b.w[2];
  const double trace = r00 + r11 + r22;
  if (trace >= r00 && trace >= r11 && trace >= r22) {
    const double t = std::sqrt(1.0 + trace);
    const double f = 0.5 / t;
    return Quat(0.5 * t, (r21 - r12) * f, (r02 - r20) * f, (r10 - r01) * f);
  }
  if (r00 >= r11 && r00 >= r22) {
    const double t = std::sqrt(1.0 + r00 - r11 - r22);
    const double f = 0.5 / t;
    return Quat((r21 - r12) * f, 0.5 * t, (r01 + r10) * f, (r02 + r20) * f);
  }
  if (r11 >= r22) {
    const double t = std::sqrt(1.0 - r00 + r11 - r22);
    const double f = 0.5 / t;
    return Quat((r02 - r20) * f, (r01 + r10) * f, 0.5 * t, (r12 + r21) * f);
  }
  const double t = std::sqrt(1.0 - r00 - r11 + r22);
  const double f = 0.5 / t;
  return Quat((r10 - r01) * f, (r02 + r20) * f, (r12 + r21) * f, 0.5 * t);
}

}  // namespace detail

// Heads of each pair, in pair order AB, AC, BC.
constexpr Head kPairFirst[kPairCount] = {Head::A, Head::A, Head::B};
constexpr Head kPairSecond[kPairCount] = {Head::B, Head::C, Head::C};

// Build a pair's geometry from its heads' nominal body boresights. False if they are (nearly)
// parallel or opposite (the two-vector attitude would be undefined).
bool makePairGeometry(const Vec3& b1_body, const Vec3& b2_body, PairGeometry& out);

// Single-head attitude: q_j2000_from_body = q_j2000_from_sensor * conj(q_body_from_sensor).
inline Quat singleHeadAttitude(const Quat& q_j2000_from_sensor, const Quat& q_body_from_sensor) {
  return q_j2000_from_sensor * q_body_from_sensor.conjugate();
}

struct PairAttitude {
  Quat q_j2000_from_pair;  // the pair's virtual body frame in J2000
  double deviation_rad;    // measured inter-boresight angle minus the nominal one
};

// Dual-boresight attitude from the two heads' boresights in J2000 (unit vectors). Symmetric in the
// two heads: it uses the bisector u ~ b1 + b2 and the difference v ~ b1 - b2, so swapping the
// heads leaves the result unchanged and a change of the inter-boresight angle is split evenly
// between them (no head is "master"). False if the boresights are degenerate (out is then the
// identity and 0). Inline: it runs for every pair of every cycle.
inline bool pairAttitude(const Vec3& b1_j2000, const Vec3& b2_j2000,
                                 const PairGeometry& geometry, PairAttitude& out) {
  detail::Basis b;
  if (!detail::makeBasis(b1_j2000, b2_j2000, b)) {
    out.q_j2000_from_pair = Quat::Identity();  // defined values on refusal, too
    out.deviation_rad = 0.0;
    return false;
  }
  // R_j2000_from_pair maps the body-frame basis onto the measured one:
  //   R [u v w]_body = [u v w]_j2000  =>  q = q([u v w]_j2000) * conj(q([u v w]_body)).
  // Both factors are unit to rounding (an orthonormal basis, a normalised constant): no
  // normalisation here; fusion normalises, and the compensator normalises its output once.
  out.q_j2000_from_pair = detail::quatOfBasis(b) * geometry.q_basis_from_body;
  // angle = 2 atan(nd / ns): the deviation from nominal by the angle-difference formula, so that
  // a few arcseconds are not computed as the difference of two angles near 1 rad.
  const double num = b.diff_norm * geometry.sum_norm - b.sum_norm * geometry.diff_norm;
  const double den = b.sum_norm * geometry.sum_norm + b.diff_norm * geometry.diff_norm;
  out.deviation_rad = 2.0 * math::arcTanSmall(num / den);
  return true;
}

// Sign-aligned sum of n quaternions that represent nearly the same rotation (each term's sign
// chosen by its dot product with the first), not normalised: the fused attitude up to its norm,
// for a caller that applies further rotations and normalises once at the end (ATT-007). At most
// 8 terms are summed.
Quat alignedSum(const Quat* q, int n);

// Average of n unit quaternions that represent nearly the same rotation (sign-aligned sum,
// normalised): the fusion of corrected pair attitudes. Second-order accurate in their spread.
inline Quat fuseAttitudes(const Quat* q, int n) { return math::normalised(alignedSum(q, n)); }

}  // namespace lfe

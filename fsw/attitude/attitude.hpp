// Attitude from star-tracker heads: single head, dual-boresight pair, inter-boresight monitor.
// Requirement IDs: docs/design/attitude.md (ATT-xxx).
//
// Frames: J2000 (inertial), body (x along track, y cross track, z nadir), sensor X (boresight +Z).
// A pair's "virtual body frame" (the seed's AB, AC, BC datum) is the body frame as two heads'
// boresights define it; with the nominal installation and no deformation it equals the body frame.
#pragma once

#include "common/eigen.hpp"
#include "common/types.hpp"

namespace lfe {

// Constant geometry of one pair, derived once from the nominal installations.
// The pair basis is u ~ b1 + b2, v ~ b1 - b2, w = u x v (orthonormal for unit b1, b2).
struct PairGeometry {
  Quat q_basis_from_body;    // conj of the nominal basis [u v w] in body
  double sum_norm;           // |b1 + b2| of the nominal boresights
  double diff_norm;          // |b1 - b2| of the nominal boresights
  double nominal_angle_rad;  // nominal inter-boresight angle = 2 atan2(diff_norm, sum_norm)
};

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
// between them (no head is "master"). False if the boresights are degenerate.
bool pairAttitude(const Vec3& b1_j2000, const Vec3& b2_j2000, const PairGeometry& geometry,
                  PairAttitude& out);

// Average of n unit quaternions that represent nearly the same rotation (sign-aligned sum,
// normalised): the fusion of corrected pair attitudes. Second-order accurate in their spread.
Quat fuseAttitudes(const Quat* q, int n);

}  // namespace lfe

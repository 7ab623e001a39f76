// Attitude unit (docs/design/attitude.md, ATT-xxx). Truth is built with Eigen AngleAxis (libm),
// independently of the code under test.
#include <cmath>
#include <cstdio>
#include <random>

#include "attitude/attitude.hpp"
#include "math/rotation.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

using lfe::Quat;
using lfe::Vec3;

namespace {
Quat aa(double a, const Vec3& axis) { return Quat(Eigen::AngleAxisd(a, axis.normalized())); }
Quat randomQuat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}
// Installation: boresight tilted from -z body.
Quat install(double tilt, double az, double roll) {
  return aa(az, Vec3::UnitZ()) * aa(M_PI - tilt, Vec3::UnitY()) * aa(roll, Vec3::UnitZ());
}
}  // namespace

TEST_GROUP(Attitude){};

// ATT-001: the pair attitude recovers the truth to <= 1e-12 rad from noiseless heads.
TEST(Attitude, PairRecoversTruth) {
  std::mt19937_64 rng(11);
  const Quat qa = install(0.7, 0.0, 0.2), qb = install(0.7, 1.9, -0.5);
  lfe::PairGeometry g;
  CHECK(lfe::makePairGeometry(lfe::math::boresightOf(qa), lfe::math::boresightOf(qb), g));
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const Quat q_true = randomQuat(rng);  // q_j2000_from_body
    const Vec3 ba = lfe::math::boresightOf(q_true * qa), bb = lfe::math::boresightOf(q_true * qb);
    lfe::PairAttitude pa;
    CHECK(lfe::pairAttitude(ba, bb, g, pa));
    worst = std::fmax(worst, q_true.angularDistance(pa.q_j2000_from_pair));
  }
  CHECK(worst <= 1e-12);
}

// ATT-002: symmetric in the two heads: swapping them gives the same attitude, and a change of
// the inter-boresight angle is split evenly (each boresight moved by half the change).
TEST(Attitude, PairIsSymmetric) {
  const Vec3 b1(0.6, 0.0, -0.8), b2(-0.3, 0.5, -0.81);
  lfe::PairGeometry g12, g21;
  CHECK(lfe::makePairGeometry(b1, b2, g12));
  CHECK(lfe::makePairGeometry(b2, b1, g21));
  // Head 1 tilts by 20 arcsec away from head 2 in their common plane.
  const double d = 20.0 * M_PI / 648000.0;
  const Vec3 axis = b1.normalized().cross(b2.normalized()).normalized();
  const Vec3 m1 = aa(-d, axis) * b1.normalized();
  lfe::PairAttitude p12, p21;
  CHECK(lfe::pairAttitude(m1, b2.normalized(), g12, p12));
  CHECK(lfe::pairAttitude(b2.normalized(), m1, g21, p21));
  CHECK(p12.q_j2000_from_pair.angularDistance(p21.q_j2000_from_pair) < 1e-15);
  // The pair frame rotates by d/2 about the common normal (hand: the bisector moves by d/2).
  DOUBLES_EQUAL(d / 2.0, p12.q_j2000_from_pair.angularDistance(Quat::Identity()), 1e-13);
  DOUBLES_EQUAL(d, p12.deviation_rad, 1e-15);
  DOUBLES_EQUAL(d, p21.deviation_rad, 1e-15);
}

// ATT-003: single-head attitude = q_j2000_from_sensor * conj(q_body_from_sensor).
TEST(Attitude, SingleHead) {
  std::mt19937_64 rng(5);
  const Quat inst = install(0.6, 2.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Quat q_true = randomQuat(rng);
    CHECK(q_true.angularDistance(lfe::singleHeadAttitude(q_true * inst, inst)) < 1e-15);
  }
}

// ATT-004: the inter-boresight angle is exact over the whole range: b2 is b1 turned by a known
// angle a (Eigen + libm), so the expected value is a itself (acos(b1 . b2) would lose digits
// near 0 and pi, where the dot product is flat).
TEST(Attitude, InterBoresightAngle) {
  for (double a = 0.002; a < 3.1405; a += 0.002) {
    const Vec3 b1 = Vec3::UnitZ(), b2 = aa(a, Vec3::UnitX()) * Vec3::UnitZ();
    lfe::PairGeometry g;
    CHECK(lfe::makePairGeometry(b1, b2, g));
    DOUBLES_EQUAL(a, g.nominal_angle_rad, 1e-14);
  }
}

// ATT-005: degenerate boresights (parallel, opposite) are refused, not divided by zero.
TEST(Attitude, DegenerateRefused) {
  lfe::PairGeometry g;
  CHECK_FALSE(lfe::makePairGeometry(Vec3::UnitZ(), Vec3::UnitZ(), g));
  CHECK_FALSE(lfe::makePairGeometry(Vec3::UnitZ(), -Vec3::UnitZ(), g));
  CHECK(lfe::makePairGeometry(Vec3::UnitZ(), Vec3::UnitX(), g));
  lfe::PairAttitude pa;
  CHECK_FALSE(lfe::pairAttitude(Vec3::UnitX(), Vec3::UnitX(), g, pa));
  CHECK(pa.q_j2000_from_pair.coeffs() == Quat::Identity().coeffs());  // defined values on refusal
  CHECK(pa.deviation_rad == 0.0);
}

// ATT-006: fusion of nearly equal attitudes is their mean rotation (second order), sign-blind.
TEST(Attitude, Fusion) {
  const Quat base = aa(0.4, Vec3(1, 1, 0));
  const double e = 30.0 * M_PI / 648000.0;
  Quat q[3] = {base * aa(e, Vec3::UnitX()), base * aa(-e, Vec3::UnitX()), base};
  q[2].coeffs() = -q[2].coeffs();  // the same rotation with the other sign
  const Quat f = lfe::fuseAttitudes(q, 3);
  CHECK(f.angularDistance(base) < 1e-15);
  Quat one[1] = {base};
  CHECK(lfe::fuseAttitudes(one, 1).angularDistance(base) < 1e-16);
}

// ATT-007: alignedSum is the sign-aligned sum that fuseAttitudes normalises, term by term.
TEST(Attitude, AlignedSum) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0, 1e-5);
  for (int i = 0; i < 1000; ++i) {
    const Quat base = randomQuat(rng);
    Quat q[3];
    for (int k = 0; k < 3; ++k) {
      q[k] = base * aa(std::fabs(n(rng)) + 1e-9, Vec3(n(rng), n(rng), 1.0));
      if ((i >> k) & 1) q[k].coeffs() = -q[k].coeffs();
    }
    const Quat s = lfe::alignedSum(q, 3);
    double want[4] = {q[0].w(), q[0].x(), q[0].y(), q[0].z()};
    for (int k = 1; k < 3; ++k) {
      const double sign = q[0].coeffs().dot(q[k].coeffs()) < 0.0 ? -1.0 : 1.0;
      want[0] += sign * q[k].w(), want[1] += sign * q[k].x(), want[2] += sign * q[k].y(), want[3] += sign * q[k].z();
    }
    DOUBLES_EQUAL(want[0], s.w(), 0.0);
    DOUBLES_EQUAL(want[1], s.x(), 0.0);
    DOUBLES_EQUAL(want[2], s.y(), 0.0);
    DOUBLES_EQUAL(want[3], s.z(), 0.0);
    const Quat f = lfe::fuseAttitudes(q, 3);
    const double inv = 1.0 / std::sqrt(s.w() * s.w() + s.x() * s.x() + s.y() * s.y() + s.z() * s.z());
    DOUBLES_EQUAL(s.w() * inv, f.w(), 0.0);
    DOUBLES_EQUAL(s.z() * inv, f.z(), 0.0);
  }
  CHECK(lfe::alignedSum(nullptr, 0).w() == 1.0);
}

// ATT-008: the pair attitude is q([u v w]_J2000) * conj(q([u v w]_body)), the rotation that maps
// the nominal basis onto the measured one. Expected: Eigen's quaternion of the matrix
// [u v w]_J2000 [u v w]_body^T, built from the same boresights with Eigen's cross product and
// normalisation (an independent path: no Shepperd branch of ours, no quaternion product).
TEST(Attitude, PairMapsTheBasis) {
  std::mt19937_64 rng(13);
  const Quat qa = install(0.7, 0.0, 0.2), qb = install(0.7, 1.9, -0.5);
  lfe::PairGeometry g;
  CHECK(lfe::makePairGeometry(lfe::math::boresightOf(qa), lfe::math::boresightOf(qb), g));
  const auto basis = [](const Vec3& b1, const Vec3& b2) {
    lfe::Mat3 m;
    m.col(0) = (b1 + b2).normalized();
    m.col(1) = (b1 - b2).normalized();
    m.col(2) = m.col(0).cross(m.col(1));
    return m;
  };
  const lfe::Mat3 body = basis(lfe::math::boresightOf(qa), lfe::math::boresightOf(qb));
  std::normal_distribution<double> tilt(0.0, 20.0 * M_PI / 648000.0);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Quat q_true = randomQuat(rng);
    // The second head tilted by up to a few tens of arcseconds: a measured basis that differs
    // from the nominal one, as in flight.
    const Quat dq = aa(std::fabs(tilt(rng)), Vec3(tilt(rng), tilt(rng), 1.0).normalized());
    const Vec3 ba = lfe::math::boresightOf(q_true * qa), bb = lfe::math::boresightOf(q_true * dq * qb);
    lfe::PairAttitude pa;
    CHECK(lfe::pairAttitude(ba, bb, g, pa));
    const Quat want(lfe::Mat3(basis(ba, bb) * body.transpose()));
    worst = std::fmax(worst, want.angularDistance(pa.q_j2000_from_pair));
  }
  std::printf("\nATT-008 pair attitude vs Eigen's basis matrix: max angle %.3g rad\n", worst);
  CHECK(worst <= 2e-15);
}

// Rotation helpers (docs/design/math.md, ROT-xxx). Expected values come from hand calculation or
// from Eigen's AngleAxis with host libm, an implementation independent of ours.
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "math/rotation.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

using lfe::Mat3;
using lfe::Quat;
using lfe::Vec3;

namespace {
Mat3 rot(const Vec3& axis, double a) { return Eigen::AngleAxisd(a, axis).toRotationMatrix(); }
Mat3 zxy(const double a[3]) {  // Rz(yaw) Rx(roll) Ry(pitch), from Eigen + libm
  return rot(Vec3::UnitZ(), a[0]) * rot(Vec3::UnitX(), a[1]) * rot(Vec3::UnitY(), a[2]);
}
}  // namespace

TEST_GROUP(Rotation){};

// ROT-001: the wire order is scalar first; Eigen is reached only through toEigen/toWire.
TEST(Rotation, WireOrderIsScalarFirst) {
  // Hand: 90 deg about +z is (w, x, y, z) = (sqrt(1/2), 0, 0, sqrt(1/2)) and maps +x to +y.
  const double h = std::sqrt(0.5);
  const Quat q = lfe::math::toEigen(lfe::WireQuat{h, 0.0, 0.0, h});
  const Vec3 v = q * Vec3::UnitX();
  DOUBLES_EQUAL(0.0, v.x(), 1e-15);
  DOUBLES_EQUAL(1.0, v.y(), 1e-15);
  const lfe::WireQuat w = lfe::math::toWire(q);
  DOUBLES_EQUAL(h, w.w, 0.0);
  DOUBLES_EQUAL(h, w.z, 0.0);
  DOUBLES_EQUAL(0.0, w.x, 0.0);
}

// ROT-002: datumRotation is Rz(yaw) Rx(roll) Ry(pitch), active, for small and large angles.
TEST(Rotation, DatumRotationOrderMatchesEigen) {
  std::mt19937_64 rng(42);
  for (double scale : {1e-4, 5e-3, 0.017, 0.3, 1.2}) {
    std::uniform_real_distribution<double> d(-scale, scale);
    for (int i = 0; i < 200; ++i) {
      const double a[3] = {d(rng), d(rng), d(rng)};
      const Mat3 got = lfe::math::datumRotation(a).toRotationMatrix();
      CHECK((got - zxy(a)).cwiseAbs().maxCoeff() < 2e-16 * 8);
    }
  }
}

// ROT-003: signs by hand: a small positive yaw turns +x towards +y; roll turns +y towards +z;
// pitch turns +z towards +x (R ~ I + [(roll, pitch, yaw)]x).
TEST(Rotation, SmallAngleSigns) {
  const double e = 1e-6;
  const double yaw[3] = {e, 0, 0}, roll[3] = {0, e, 0}, pitch[3] = {0, 0, e};
  DOUBLES_EQUAL(e, (lfe::math::datumRotation(yaw) * Vec3::UnitX()).y(), 1e-18);
  DOUBLES_EQUAL(e, (lfe::math::datumRotation(roll) * Vec3::UnitY()).z(), 1e-18);
  DOUBLES_EQUAL(e, (lfe::math::datumRotation(pitch) * Vec3::UnitZ()).x(), 1e-18);
}

// ROT-004: datumAngles inverts datumRotation (ground extraction = board application).
TEST(Rotation, AnglesRoundTrip) {
  std::mt19937_64 rng(7);
  for (double scale : {1e-5, 0.017, 0.5, 1.4}) {
    std::uniform_real_distribution<double> d(-scale, scale);
    for (int i = 0; i < 500; ++i) {
      const double a[3] = {d(rng), d(rng), d(rng)};
      double back[3];
      lfe::math::datumAngles(zxy(a), back);
      for (int k = 0; k < 3; ++k) DOUBLES_EQUAL(a[k], back[k], 4e-16 + 2e-16 * std::fabs(a[k]) * 4);
    }
  }
}

// ROT-005: applying a correction and re-applying its inverse rotation is the identity.
TEST(Rotation, CorrectionComposition) {
  const double a[3] = {3e-5, -7e-5, 1.1e-4};
  const Quat q_j2000_from_src = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  const Quat q_j2000_from_target = lfe::math::applyDatumCorrection(q_j2000_from_src, a);
  const Quat back = q_j2000_from_target * lfe::math::datumRotation(a);  // * q_target_from_src
  CHECK(lfe::math::angleBetween(back, q_j2000_from_src) < 1e-15);
  // The three turns against Eigen's product q * conj(d) of the same rotation, for angles up to
  // 1 degree (a valid table's limit) and up to 0.3 rad: within 4 ulp of 1 per component.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  double worst = 0.0;
  for (double lim : {0.017, 0.3}) {
    std::uniform_real_distribution<double> angle(-lim, lim);
    for (int i = 0; i < 2000; ++i) {
      const Quat q = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
      const double b[3] = {angle(rng), angle(rng), angle(rng)};
      const Quat got = lfe::math::applyDatumCorrection(q, b);
      const Quat want = q * lfe::math::datumRotation(b).conjugate();
      worst = std::fmax(worst, (got.coeffs() - want.coeffs()).cwiseAbs().maxCoeff());
    }
  }
  std::printf("\nROT-005 correction turns vs Eigen's product, large angles: max %.3g\n", worst);
  CHECK(worst <= 4.0 * 2.220446049250313e-16);
}

// ROT-010: for angles that pass isTinyDatum the correction (three turns from ROT-008's half-angle
// series) is within 4 ulp of 1 (8.9e-16) per component of Eigen's q * conj(datumRotation(angles))
// of the same series; just outside the range the sinCosSmall half-angles, within the same bound.
TEST(Rotation, TinyCorrectionTurns) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> share(0.0, 1.0);
  double worst = 0.0;
  const int cases = 20000;
  for (int i = 0; i < cases; ++i) {
    const Quat q = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
    // |yaw| + |roll| + |pitch| up to the limit, split at random, random signs.
    const double total = lfe::math::kTinyDatumAngle_rad * share(rng);
    const double f0 = share(rng), f1 = share(rng) * (1.0 - f0);
    double a[3] = {total * f0, total * f1, total * (1.0 - f0 - f1)};
    for (double& v : a) v = share(rng) < 0.5 ? -v : v;
    if (!lfe::math::isTinyDatum(a[0], a[1], a[2])) continue;  // the sum rounded up past it
    const Quat tiny = lfe::math::applyDatumCorrection(q, a);
    const Quat want = q * lfe::math::datumRotation(a).conjugate();
    worst = std::fmax(worst, (tiny.coeffs() - want.coeffs()).cwiseAbs().maxCoeff());
  }
  std::printf("\nROT-010 tiny correction turns vs Eigen's product, %d cases: max %.3g\n", cases, worst);
  CHECK(worst <= 4.0 * 2.220446049250313e-16);
  // By hand: a pure pitch p turns q = 1 to conj(qy(p)) = (cos p/2, 0, -sin p/2, 0).
  const double p[3] = {0.0, 0.0, 4e-4};
  const Quat r = lfe::math::applyDatumCorrection(Quat::Identity(), p);
  DOUBLES_EQUAL(std::cos(2e-4), r.w(), 1e-16);
  DOUBLES_EQUAL(-std::sin(2e-4), r.y(), 1e-19);
  DOUBLES_EQUAL(0.0, r.x(), 0.0);
  DOUBLES_EQUAL(0.0, r.z(), 0.0);
  // Just outside: the sinCosSmall half-angles, the same turns.
  const double out[3] = {6e-4, -3e-4, 1.5e-4};
  CHECK(!lfe::math::isTinyDatum(out[0], out[1], out[2]));
  const Quat q = Quat(0.3, -0.5, 0.7, 0.1).normalized();
  const Quat got = lfe::math::applyDatumCorrection(q, out);
  const Quat want = q * lfe::math::datumRotation(out).conjugate();
  CHECK((got.coeffs() - want.coeffs()).cwiseAbs().maxCoeff() <= 4.0 * 2.220446049250313e-16);
}

// ROT-006: boresightOf is the third column of R(q); angleBetween against Eigen's angularDistance.
TEST(Rotation, BoresightAndAngle) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 200; ++i) {
    const Quat q = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Vec3 b = lfe::math::boresightOf(q);
    CHECK((b - q.toRotationMatrix().col(2)).norm() < 1e-15);
    const Quat p = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
    DOUBLES_EQUAL(q.angularDistance(p), lfe::math::angleBetween(q, p), 1e-12);
  }
  const double tiny[3] = {1e-9, 0, 0};
  DOUBLES_EQUAL(1e-9, lfe::math::angleBetween(Quat::Identity(), lfe::math::datumRotation(tiny)), 1e-22);
}

// ROT-007: outside the short series' range datumRotation takes sinCosSmall of each half-angle: the
// result is bit-identical to composing sinCosSmall's half-angle values by hand, over the kernel's
// range and beyond it (where sinCosSmall falls back to sinCos).
TEST(Rotation, DatumRotationMatchesSinCosSmall) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> d(-2.0 * lfe::math::kSmallAngleMax_rad, 2.0 * lfe::math::kSmallAngleMax_rad);
  for (int i = 0; i < 200000; ++i) {
    double a[3] = {d(rng), d(rng), d(rng)};
    if (i % 7 == 0) a[i % 3] = 0.0;
    if (i % 1000 == 1) {  // just outside the short series' range in one angle (ROT-008): this path
      a[0] = std::nextafter(lfe::math::kTinyDatumAngle_rad, 1.0) * (i % 2000 == 1 ? -1.0 : 1.0);
      a[1] *= 0.01, a[2] *= 0.01;
    }
    if (std::fabs(a[0]) + std::fabs(a[1]) + std::fabs(a[2]) <= lfe::math::kTinyDatumAngle_rad) {
      continue;  // the short series (ROT-008)
    }
    double sz, cz, sx, cx, sy, cy;
    lfe::math::sinCosSmall(0.5 * a[0], sz, cz);
    lfe::math::sinCosSmall(0.5 * a[1], sx, cx);
    lfe::math::sinCosSmall(0.5 * a[2], sy, cy);
    const double pw = cz * cx, px = cz * sx, py = sz * sx, pz = cx * sz;
    const double want[4] = {pw * cy - py * sy, px * cy - pz * sy, pw * sy + py * cy, pz * cy + px * sy};
    const Quat q = lfe::math::datumRotation(a);
    const double got[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int k = 0; k < 4; ++k) {
      CHECK(std::memcmp(&got[k], &want[k], sizeof(double)) == 0);
    }
  }
}

// ROT-009: boresightOfScaled(q) is the boresight of q / |q| for any non-zero q.
TEST(Rotation, BoresightOfScaled) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> scale(0.5, 2.0);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Quat q = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
    const double k = i % 2 == 0 ? scale(rng) : 1.0 + 1e-6 * n(rng);  // interpolated: |q| = 1 - O(1e-9)
    Quat s = q;
    s.coeffs() *= k;
    const Vec3 want = q.toRotationMatrix().col(2);
    worst = std::fmax(worst, (lfe::math::boresightOfScaled(s) - want).norm());
    worst = std::fmax(worst, (lfe::math::boresightOfScaled(q) - lfe::math::boresightOf(q)).norm());
  }
  std::printf("\nROT-009 boresightOfScaled vs the unit boresight: max %.3g\n", worst);
  CHECK(worst < 2e-15);
}

#if LDBL_MANT_DIG >= 64
// ROT-008: for |yaw| + |roll| + |pitch| <= kTinyDatumAngle_rad datumRotation's short series is within its bound of
// the exact quaternion of Rz(yaw) Rx(roll) Ry(pitch) (long double sinl/cosl of the half-angles,
// composed in long double). Left out where long double is double (Cortex-M7's newlib). The cross
// builds (LFE_TEST_REDUCED_GRID, tests/CMakeLists.txt) run a tenth of the random cases, the edge
// combinations all the same: qemu-ppc emulates the long double arithmetic in software, and the
// full grid took ~235 s there; the host runs the full grid.
#ifdef LFE_TEST_REDUCED_GRID
constexpr int kTinySeriesDraws = 40000;
#else
constexpr int kTinySeriesDraws = 400000;
#endif
TEST(Rotation, TinyDatumRotationSeries) {
  std::mt19937_64 rng(8);
  const double lim = lfe::math::kTinyDatumAngle_rad;
  std::uniform_real_distribution<double> d(-lim, lim);
  double worst_vec = 0.0, worst_w = 0.0, worst_rot = 0.0;
  const double edges[] = {0.0, lim, -lim, 1e-12, -3e-9, 5e-4, -2e-4};
  int n = 0;
  for (int i = 0; i < kTinySeriesDraws; ++i) {
    double a[3] = {d(rng), d(rng), d(rng)};
    if (i < 7 * 7 * 7) {  // every combination of the edge values (those inside the range below)
      a[0] = edges[i % 7], a[1] = edges[(i / 7) % 7], a[2] = edges[i / 49];
    } else if (i % 3 == 0) {
      std::uniform_real_distribution<double> e(-1e-5, 1e-5);  // the models' few arcseconds
      a[0] = e(rng), a[1] = e(rng), a[2] = e(rng);
    } else if (i % 3 == 1) {  // one angle up to the whole range, the other two sharing the rest
      a[1] *= 0.5 * (1.0 - std::fabs(a[0]) / lim), a[2] = std::copysign(lim - std::fabs(a[0]) - std::fabs(a[1]), a[2]);
    }
    if (!(std::fabs(a[0]) + std::fabs(a[1]) + std::fabs(a[2]) <= lim)) {
      continue;  // outside the short series' range
    }
    ++n;
    const long double sz = std::sin(0.5L * a[0]), cz = std::cos(0.5L * a[0]);
    const long double sx = std::sin(0.5L * a[1]), cx = std::cos(0.5L * a[1]);
    const long double sy = std::sin(0.5L * a[2]), cy = std::cos(0.5L * a[2]);
    const long double pw = cz * cx, px = cz * sx, py = sz * sx, pz = cx * sz;
    const long double e[4] = {pw * cy - py * sy, px * cy - pz * sy, pw * sy + py * cy, pz * cy + px * sy};
    const Quat q = lfe::math::datumRotation(a);
    const long double g[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int k = 1; k < 4; ++k) worst_vec = std::fmax(worst_vec, static_cast<double>(std::fabs(g[k] - e[k])));
    worst_w = std::fmax(worst_w, static_cast<double>(std::fabs(g[0] - e[0])));
    // Rotation error: 2 |vector part of conj(e) * (g / |g|)|, in long double.
    const long double ng = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2] + g[3] * g[3]);
    const long double h[4] = {g[0] / ng, g[1] / ng, g[2] / ng, g[3] / ng};
    const long double vx = e[0] * h[1] - e[1] * h[0] - e[2] * h[3] + e[3] * h[2];
    const long double vy = e[0] * h[2] - e[2] * h[0] - e[3] * h[1] + e[1] * h[3];
    const long double vz = e[0] * h[3] - e[3] * h[0] - e[1] * h[2] + e[2] * h[1];
    worst_rot = std::fmax(worst_rot, static_cast<double>(2.0L * std::sqrt(vx * vx + vy * vy + vz * vz)));
  }
  std::printf("\nROT-008 short series, %d cases, |yaw| + |roll| + |pitch| <= %.0e rad: vector part %.3g, w %.3g, "
              "rotation %.3g rad\n", n, lim, worst_vec, worst_w, worst_rot);
  CHECK(n > kTinySeriesDraws / 2);
  CHECK(worst_vec <= 1e-18);
  CHECK(worst_w <= 4.5e-16);  // 2 ulp of 1: the rounding of the cosines and of the composition
  CHECK(worst_rot <= 2e-18);
}
#endif

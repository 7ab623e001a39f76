// Ground attitude smoothing (ground/inversion/attitude_smoothing): docs/design/positioning.md POS-009..010.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "geometry/geometry.hpp"
#include "inversion/attitude_smoothing.hpp"
#include "inversion/board_pose.hpp"

#include "CppUTest/TestHarness.h"

using namespace lfe;
using namespace lfe::sim;

namespace {

constexpr double kTc = 1.4e9;
constexpr double kW = 2.0 * M_PI / 5676.0;  // orbital rate [rad/s]

CameraPose orbitPose(double tau) {
  CameraPose p;
  const double r = 6.868e6, v = r * kW, a = kW * tau;
  p.r_antenna_gcrs_m = Vec3(r * std::cos(a), 0.0, r * std::sin(a));
  p.v_gcrs_m_s = Vec3(-v * std::sin(a), 0.0, v * std::cos(a));
  p.q_body_from_cam = Quat::Identity();
  return p;
}

// A board pose sampled at 0.1 s: q = q_orbit delta(tau) Exp(noise_k), k the nearest sample.
struct Board {
  Quat delta0;
  Vec3 rate_rad_s = Vec3::Zero();
  std::vector<Vec3> noise;  // k = -200..200
  CameraPose operator()(double t0, double dt) const {
    const double tau = (t0 - kTc) + dt;
    CameraPose p = orbitPose(tau);
    const int k = static_cast<int>(std::lround(tau / 0.1));
    const Vec3 n = noise.empty() ? Vec3::Zero() : noise[static_cast<size_t>(k + 200)];
    p.q_gcrs_from_body = nadirAttitude(p.r_antenna_gcrs_m, p.v_gcrs_m_s) * delta0 * rotationVector(rate_rad_s * tau) *
                         rotationVector(n);
    return p;
  }
};

double angleArcsec(const Quat& a, const Quat& b) {
  return 2.0 * std::asin(std::min(1.0, (a.conjugate() * b).vec().norm())) / kArcsecHost;
}

Vec3 errorArcsec(const Quat& est, const Quat& truth) {
  const Quat d = truth.conjugate() * est;
  return 2.0 * d.vec() / kArcsecHost * (d.w() < 0 ? -1.0 : 1.0);
}

}  // namespace

TEST_GROUP(AttitudeSmoothing){};

// POS-009: a constant attitude in the orbit frame plus white noise (10" per axis, 0.1 s samples)
// is recovered at the centre to sigma / sqrt(n) (n = 381 samples over 38 s; degree 1 has the
// variance of the mean at the centre of a symmetric window).
TEST(AttitudeSmoothing, ConstantPlusWhiteNoiseToSigmaOverRootN) {
  const double sigma = 10.0 * kArcsecHost;
  SmoothingOptions o;
  o.window_s = 38.0;
  o.degree = 1;
  double ss = 0.0;
  int m = 0, n = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, sigma);
    Board b;
    b.delta0 = rotationVector(Vec3(0.4, -0.1, 0.02));  // a 23 deg side swing and more
    for (int k = -200; k <= 200; ++k) b.noise.push_back(Vec3(g(rng), g(rng), g(rng)));
    const SmoothedAttitude s(b, kTc, o);
    n = s.samples();
    const Quat est = s.at(orbitPose(0.0), 0.0);
    const Vec3 e = errorArcsec(est, nadirAttitude(orbitPose(0.0).r_antenna_gcrs_m, orbitPose(0.0).v_gcrs_m_s) * b.delta0);
    ss += e.squaredNorm();
    m += 3;
  }
  const double rms = std::sqrt(ss / m), expected = 10.0 / std::sqrt(static_cast<double>(n));
  std::printf("\nPOS-009 %d samples: centre error RMS %.4f\" against sigma/sqrt(n) %.4f\"\n", n, rms, expected);
  LONGS_EQUAL(381, n);
  CHECK(rms > 0.7 * expected && rms < 1.3 * expected);
}

// POS-010: a slow linear drift (0.05"/s and less per axis, the thermal deformation's order) is kept:
// the smoothed attitude equals the drifting one to 1e-4" across the window.
TEST(AttitudeSmoothing, LinearDriftKept) {
  Board b;
  b.delta0 = rotationVector(Vec3(-0.3, 0.05, 0.0));
  b.rate_rad_s = Vec3(0.05, -0.03, 0.02) * kArcsecHost;
  SmoothingOptions o;
  o.window_s = 38.0;
  const SmoothedAttitude s(b, kTc, o);
  double worst = 0.0;
  for (double tau : {-15.0, -1.05, 0.0, 0.7, 1.05, 15.0}) {
    worst = std::max(worst, angleArcsec(s.at(orbitPose(tau), tau), b(kTc, tau).q_gcrs_from_body));
  }
  std::printf("POS-010 drift 0.05\"/s: worst %.2e\"\n", worst);
  CHECK(worst < 1e-4);
  // Degree 0 cannot keep it (the test would see a constant): 0.05"/s x 15 s = 0.75" at the end.
  o.degree = 0;
  const SmoothedAttitude c(b, kTc, o);
  CHECK(angleArcsec(c.at(orbitPose(15.0), 15.0), b(kTc, 15.0).q_gcrs_from_body) > 0.5);
}

// POS-011: a window without attitude is refused as the unsmoothed pose refuses it.
TEST(AttitudeSmoothing, NoAttitudeRefused) {
  const PoseFunction none = [](double, double) -> CameraPose { throw BoardAttitudeUnavailable("none"); };
  SmoothingOptions o;
  o.window_s = 38.0;
  CHECK_THROWS(BoardAttitudeUnavailable, SmoothedAttitude(none, kTc, o));
}

// The attitude inversion from control points (docs/design/external-fit.md, EXT-001..004): a known
// attitude from noiseless points, the error against the reported covariance with 0.3 px noise,
// outlier rejection, collinear points refused. The poses come from a simulator scenario (a test
// fixture; the ground's own pose sources are checked against it in tests/sim/world, EXT-008).
#include <cmath>
#include <cstdio>
#include <random>

#include "geometry/geometry.hpp"
#include "inversion/attitude_inversion.hpp"
#include "world/scenario.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

using lfe::Mat3;
using lfe::Quat;
using lfe::Vec3;
using namespace lfe::sim;
constexpr double kDeg = kDegHost;
constexpr double kAs = kArcsecHost;
constexpr double kStart = 1400000000.0;
constexpr double kT0 = kStart + 600.0;

Scenario nadirScenario() {
  Scenario s;
  s.t_start_gps_s = kStart;
  s.days = 0.02;
  return s;
}

// A known attitude: the orbit frame of the truth state times a fixed delta (25 deg side swing and
// tens of arcseconds about each axis); the camera installation is the identity.
const Quat kDelta = (Quat(Eigen::AngleAxisd(25.0 * kDeg, Vec3::UnitX())) *
                     rotationVector(Vec3(31.0, -47.0, 120.0) * kAs)).normalized();
PoseFunction knownPose(const ScenarioModel& m) {
  const PoseFunction truth = truthPose(m);
  return [truth](double t0, double dt) {
    CameraPose p = truth(t0, dt);
    p.q_gcrs_from_body = nadirAttitude(p.r_antenna_gcrs_m, p.v_gcrs_m_s) * kDelta;
    p.q_body_from_cam = Quat::Identity();
    return p;
  };
}

// n points over 2 s of lines and the whole line, on a 300 m flat height, projected exactly;
// noise_px per coordinate and n_out outliers of 5..30 px added.
ControlPointFile points(const PushbroomCamera& cam, int n, double noise_px, int n_out, uint64_t seed) {
  ControlPointFile f;
  f.site = "Test";
  f.pass_id = "p000";
  f.t0_gps_s = cam.t0();
  f.line_rate_hz = cam.model().line_rate_hz;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> g(0.0, noise_px > 0.0 ? noise_px : 1.0);
  for (int k = 0; k < n; ++k) {
    const double line = 2.0 * f.line_rate_hz * uni(rng), sample = (cam.model().detectors - 1) * uni(rng);
    GroundPoint gp;
    ImagePoint ip;
    CHECK(cam.locate(line, sample, 300.0, gp) == CameraStatus::Ok);
    CHECK(cam.project(gp.itrf_m, ip, line) == CameraStatus::Ok);
    ControlPoint p{k + 1, gp.lat_rad / kDeg, gp.lon_rad / kDeg, gp.h_m, ip.line, ip.sample, false};
    if (noise_px > 0.0) {
      p.line += g(rng);
      p.sample += g(rng);
    }
    if (k < n_out) {
      const double r = 5.0 + 25.0 * uni(rng), a = 6.283185307179586 * uni(rng);
      p.line += r * std::cos(a);
      p.sample += r * std::sin(a);
      p.truth_outlier = true;
    }
    f.points.push_back(p);
  }
  return f;
}

// Error rotation e of q_est = q_true Exp(e) [rad].
Vec3 errorOf(const Quat& q_true, const Quat& q_est) {
  const Eigen::AngleAxisd aa(q_true.conjugate() * q_est);
  return aa.angle() * aa.axis() * (aa.angle() > 3.14159265358979 ? -1.0 : 1.0);
}

Quat trueCam(const PushbroomCamera& cam, double t) {
  const LineGeometry g = cam.geometryAt(t - cam.t0());
  return Quat(g.R_gcrs_from_cam);
}

}  // namespace

TEST_GROUP(AttitudeInversion){};

// EXT-001: noiseless control points give the known attitude to <= 0.05" (issue requirement).
TEST(AttitudeInversion, NoiselessPointsRecoverKnownAttitude) {
  const ScenarioModel m(nadirScenario());
  const PushbroomCamera cam(m.scenario().camera_model, knownPose(m), m.frames(), kT0);
  for (int n : {2, 3, 60}) {
    const ControlPointFile f = points(cam, n, 0.0, 0, 7);
    const auto w = invertAttitude(f, cam, InversionOptions{});
    CHECK_EQUAL(1u, w.size());
    CHECK_TRUE(w[0].ok);
    CHECK_EQUAL(n, w[0].used);
    const double err = errorOf(trueCam(cam, w[0].t_gps_s), w[0].q_gcrs_from_cam).norm() / kAs;
    std::printf("\n  EXT-001 n=%d: error %.6f\", RMS %.2e px ", n, err, w[0].rms_px);
    CHECK(err <= 0.05);
  }
}

// EXT-002: with 0.3 px noise the error lies within the reported covariance (chi-square, 3 dof,
// 99.9 %: 16.27) in every one of 20 seeds, and per axis within 3.5 sigma.
TEST(AttitudeInversion, NoisyErrorWithinReportedCovariance) {
  const ScenarioModel m(nadirScenario());
  const PushbroomCamera cam(m.scenario().camera_model, knownPose(m), m.frames(), kT0);
  double chi2_sum = 0.0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const ControlPointFile f = points(cam, 60, 0.3, 0, seed);
    const auto w = invertAttitude(f, cam, InversionOptions{});
    CHECK_TRUE(w[0].ok);
    const Vec3 e = errorOf(trueCam(cam, w[0].t_gps_s), w[0].q_gcrs_from_cam);
    const double chi2 = e.dot(w[0].cov_rad2.inverse() * e);
    chi2_sum += chi2;
    CHECK(chi2 < 16.27);
    for (int a = 0; a < 3; ++a) CHECK(std::fabs(e[a]) <= 3.5 * std::sqrt(w[0].cov_rad2(a, a)));
    CHECK(std::fabs(w[0].rms_px - 0.3) < 0.08);
    if (seed == 1) {
      std::printf("\n  EXT-002: error x/y/z %.3f/%.3f/%.3f\", sigma %.3f/%.3f/%.3f\", RMS %.3f px ", e[0] / kAs,
                  e[1] / kAs, e[2] / kAs, std::sqrt(w[0].cov_rad2(0, 0)) / kAs, std::sqrt(w[0].cov_rad2(1, 1)) / kAs,
                  std::sqrt(w[0].cov_rad2(2, 2)) / kAs, w[0].rms_px);
    }
  }
  std::printf("\n  EXT-002: mean chi-square %.2f (expected 3) ", chi2_sum / 20.0);
  CHECK(chi2_sum / 20.0 < 6.0);
}

// EXT-003: injected outliers (5..30 px) are rejected, the good points kept, the attitude unharmed.
TEST(AttitudeInversion, OutliersRejected) {
  const ScenarioModel m(nadirScenario());
  const PushbroomCamera cam(m.scenario().camera_model, knownPose(m), m.frames(), kT0);
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const ControlPointFile f = points(cam, 60, 0.3, 3, 100 + seed);
    const auto w = invertAttitude(f, cam, InversionOptions{});
    CHECK_TRUE(w[0].ok);
    CHECK_EQUAL(3, w[0].truth_outliers_rejected);
    CHECK_EQUAL(0, w[0].truth_outliers_kept);
    CHECK(w[0].rejected <= 4);  // at most one good point lost
    const Vec3 e = errorOf(trueCam(cam, w[0].t_gps_s), w[0].q_gcrs_from_cam);
    CHECK(e.dot(w[0].cov_rad2.inverse() * e) < 16.27);
  }
}

// EXT-004: two coincident directions cannot fix the attitude: refused, not a wrong answer.
TEST(AttitudeInversion, CollinearPointsRefused) {
  const ScenarioModel m(nadirScenario());
  const PushbroomCamera cam(m.scenario().camera_model, knownPose(m), m.frames(), kT0);
  ControlPointFile f = points(cam, 1, 0.0, 0, 3);
  f.points.push_back(f.points[0]);
  f.points[1].id = 2;
  const auto w = invertAttitude(f, cam, InversionOptions{});
  CHECK_FALSE(w[0].ok);
}


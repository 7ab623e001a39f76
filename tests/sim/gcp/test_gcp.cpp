// Calibration-field control points and the attitude inversion (docs/design/external-fit.md,
// EXT-xxx): a known attitude from noiseless points, the error against the reported covariance
// with 0.3 px noise, outlier rejection, the control-point file round trip, the simulated passes of
// the generator (deterministic, telemetry unchanged) and their inversion against the truth.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "geometry/geometry.hpp"
#include "inversion/attitude_inversion.hpp"
#include "io/camera_file.hpp"
#include "io/orbit_file.hpp"
#include "io/plan_file.hpp"
#include "world/calibration_field.hpp"
#include "world/generate.hpp"
#include "world/scenario.hpp"
#include "math/rotation.hpp"
#include "support/files.hpp"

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

std::string tempDir() { return lfe::test::tempDir("lfe-gcp"); }
using lfe::test::slurp;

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

TEST_GROUP(Gcp){};

// EXT-001: noiseless control points give the known attitude to <= 0.05" (issue requirement).
TEST(Gcp, NoiselessPointsRecoverKnownAttitude) {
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
TEST(Gcp, NoisyErrorWithinReportedCovariance) {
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
TEST(Gcp, OutliersRejected) {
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
TEST(Gcp, CollinearPointsRefused) {
  const ScenarioModel m(nadirScenario());
  const PushbroomCamera cam(m.scenario().camera_model, knownPose(m), m.frames(), kT0);
  ControlPointFile f = points(cam, 1, 0.0, 0, 3);
  f.points.push_back(f.points[0]);
  f.points[1].id = 2;
  const auto w = invertAttitude(f, cam, InversionOptions{});
  CHECK_FALSE(w[0].ok);
}

// EXT-005: the control-point file round trip (docs/icd/control-points.md), and its errors.
TEST(Gcp, FileRoundTrip) {
  const ScenarioModel m(nadirScenario());
  const PushbroomCamera cam(m.scenario().camera_model, knownPose(m), m.frames(), kT0);
  ControlPointFile f = points(cam, 20, 0.3, 2, 5);
  const std::string dir = tempDir(), path = dir + "/Test-p000.csv";
  writeControlPoints(path, f);
  const ControlPointFile g = readControlPoints(path);
  STRCMP_EQUAL(f.site.c_str(), g.site.c_str());
  STRCMP_EQUAL(f.pass_id.c_str(), g.pass_id.c_str());
  DOUBLES_EQUAL(f.t0_gps_s, g.t0_gps_s, 0.0);
  DOUBLES_EQUAL(f.line_rate_hz, g.line_rate_hz, 0.0);
  CHECK_EQUAL(f.points.size(), g.points.size());
  for (size_t k = 0; k < f.points.size(); ++k) {
    CHECK_EQUAL(f.points[k].id, g.points[k].id);
    DOUBLES_EQUAL(f.points[k].lat_deg, g.points[k].lat_deg, 5e-13);
    DOUBLES_EQUAL(f.points[k].lon_deg, g.points[k].lon_deg, 5e-13);
    DOUBLES_EQUAL(f.points[k].h_m, g.points[k].h_m, 5e-7);
    DOUBLES_EQUAL(f.points[k].line, g.points[k].line, 5e-7);
    DOUBLES_EQUAL(f.points[k].sample, g.points[k].sample, 5e-7);
    CHECK_EQUAL(f.points[k].truth_outlier, g.points[k].truth_outlier);
  }
  writeControlPoints(dir + "/again.csv", g);
  CHECK(slurp(path) == slurp(dir + "/again.csv"));
  std::string text = slurp(path);
  text.replace(text.find("points,20"), 9, "points,21");
  std::ofstream(dir + "/bad.csv") << text;
  try {
    readControlPoints(dir + "/bad.csv");
    FAIL("a wrong point count was accepted");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("bad.csv") != std::string::npos);
  }
  std::system(("rm -rf " + dir).c_str());
}

// EXT-006: lfe-sim generate with gcp on: a file per pass, byte-identical for the same seed, the
// telemetry and truth the same as with gcp off; the passes invert to the true camera attitude and
// the series to the true Ext angles within the reported sigmas.
TEST(Gcp, GeneratorPassesDeterministicAndInvertible) {
  Scenario s = loadScenario(std::string(LFE_SOURCE_DIR) + "/sim/scenarios/paper-like.json");
  s.days = 1.0;
  double first_end = 0.0;
  {
    const ScenarioModel probe(s);
    CHECK(!probe.manoeuvres().empty());
    first_end = probe.manoeuvres()[0].t_end_s;
  }
  s.days = (first_end - s.t_start_gps_s + 120.0) / 86400.0;
  s.gcp.enabled = true;
  const std::string d1 = tempDir(), d2 = tempDir(), d3 = tempDir();
  generateScenario(s, d1);
  generateScenario(s, d2);
  Scenario off = s;
  off.gcp.enabled = false;
  generateScenario(off, d3);
  const ScenarioModel model(s);
  CHECK_EQUAL(1u, model.manoeuvres().size());
  const Manoeuvre& man = model.manoeuvres()[0];
  const std::string name = "/gcp/" + man.site + "-p000.csv";
  CHECK(slurp(d1 + name) == slurp(d2 + name));
  CHECK(slurp(d1 + "/telemetry/day-01.bin") == slurp(d3 + "/telemetry/day-01.bin"));
  CHECK(slurp(d1 + "/truth/day-01.csv") == slurp(d3 + "/truth/day-01.csv"));

  const ControlPointFile f = readControlPoints(d1 + name);
  CHECK_EQUAL(s.gcp.points, static_cast<int>(f.points.size()));
  const PushbroomCamera cam(s.camera_model, truthPose(model), model.frames(), f.t0_gps_s);
  const auto w = invertAttitude(f, cam, InversionOptions{});
  CHECK_TRUE(w[0].ok);
  int injected = 0;
  for (const ControlPoint& p : f.points) injected += p.truth_outlier ? 1 : 0;
  CHECK_EQUAL(injected, w[0].truth_outliers_rejected);
  const Vec3 e = errorOf(trueCam(cam, w[0].t_gps_s), w[0].q_gcrs_from_cam);
  const ReferenceAttitude ref = loadReferenceFromTruth({d1 + "/truth/day-01.csv"});
  Quat q_ref;
  CHECK_TRUE(ref.at(w[0].t_gps_s, q_ref));
  const DatumSample d = datumSample(w[0], q_ref, model.stateAt(w[0].t_gps_s).u_rad);
  const ScenarioModel::State st = model.stateAt(w[0].t_gps_s);
  const double u = st.u_rad;
  const double ext[3] = {s.camera_deformation[0].at(u), s.camera_deformation[1].at(u), s.camera_deformation[2].at(u)};
  std::printf("\n  EXT-006 %s: %d used, %d rejected (%d injected), RMS %.3f px; error %.3f/%.3f/%.3f\" "
              "(sigma %.3f/%.3f/%.3f\"); Ext yaw/roll/pitch %.3f/%.3f/%.3f\" true %.3f/%.3f/%.3f\" ",
              man.site.c_str(), w[0].used, w[0].rejected, injected, w[0].rms_px, e[0] / kAs, e[1] / kAs, e[2] / kAs,
              std::sqrt(w[0].cov_rad2(0, 0)) / kAs, std::sqrt(w[0].cov_rad2(1, 1)) / kAs,
              std::sqrt(w[0].cov_rad2(2, 2)) / kAs, d.angles_arcsec[0], d.angles_arcsec[1], d.angles_arcsec[2], ext[0],
              ext[1], ext[2]);
  CHECK(e.dot(w[0].cov_rad2.inverse() * e) < 16.27);
  for (int a = 0; a < 3; ++a) CHECK(std::fabs(d.angles_arcsec[a] - ext[a]) <= 4.0 * d.sigma_arcsec[a] + 0.05);

  // The same pass without noise and outliers: the true (deforming) camera attitude to <= 0.05".
  GcpOptions clean = s.gcp;
  clean.noise_px = 0.0;
  clean.outlier_rate = 0.0;
  const ControlPointFile fc = simulatePass(model, man, clean, s.seed, 0);
  const auto wc = invertAttitude(fc, cam, InversionOptions{});
  CHECK_TRUE(wc[0].ok);
  CHECK_EQUAL(clean.points, wc[0].used);
  const Vec3 ec = errorOf(trueCam(cam, wc[0].t_gps_s), wc[0].q_gcrs_from_cam) / kAs;
  const double err = ec.norm();
  std::printf("\n  EXT-006 noiseless pass: error %.6f\" (x/y/z %.6f/%.6f/%.6f\"), RMS %.2e px ", err, ec[0], ec[1],
              ec[2], wc[0].rms_px);
  CHECK(err <= 0.05);
  std::system(("rm -rf " + d1 + " " + d2 + " " + d3).c_str());
}

// EXT-008: the ground's own inputs as generate writes them (camera.csv, orbit.csv, manoeuvres.csv:
// docs/icd/camera-file.md, orbit-file.md, plan-file.md) give the pass the same camera attitude as
// the simulator's truth pose, to 1e-6", and the same argument of latitude: the ground needs no
// scenario.
TEST(Gcp, GroundFilesGiveTheTruthPosesInversion) {
  Scenario s = loadScenario(std::string(LFE_SOURCE_DIR) + "/sim/scenarios/paper-like.json");
  s.days = 1.0;
  double first_end = 0.0;
  {
    const ScenarioModel probe(s);
    first_end = probe.manoeuvres()[0].t_end_s;
  }
  s.days = (first_end - s.t_start_gps_s + 120.0) / 86400.0;
  const std::string dir = tempDir();
  generateScenario(s, dir);
  const ScenarioModel model(s);
  const Manoeuvre& man = model.manoeuvres()[0];
  const ControlPointFile f = readControlPoints(dir + "/gcp/" + man.site + "-p000.csv");
  const PushbroomCamera truth_cam(s.camera_model, truthPose(model), model.frames(), f.t0_gps_s);
  const std::vector<WindowAttitude> want = invertAttitude(f, truth_cam, InversionOptions{});

  const CameraModel camera = readCameraFile(dir + "/camera.csv");
  const Orbit orbit = readOrbitFile(dir + "/orbit.csv");
  const std::vector<PlannedManoeuvre> plan = readPlanFile(dir + "/manoeuvres.csv");
  const PlannedManoeuvre* pm = findManoeuvre(plan, f.site, f.t0_gps_s);
  CHECK(pm != nullptr);
  DOUBLES_EQUAL(man.t_centre_gps_s, pm->t_centre_gps_s, 0.0);
  DOUBLES_EQUAL(s.swing_hold_s, pm->hold_s, 0.0);
  const EarthFrames frames(orbit.tBegin() - 3600.0, orbit.tEnd() + 3600.0);
  const PushbroomCamera cam(camera, plannedPose(orbit, *pm), frames, f.t0_gps_s);
  const std::vector<WindowAttitude> got = invertAttitude(f, cam, InversionOptions{});
  CHECK_EQUAL(want.size(), got.size());
  CHECK_TRUE(got[0].ok);
  CHECK_EQUAL(want[0].used, got[0].used);
  const double diff = errorOf(want[0].q_gcrs_from_cam, got[0].q_gcrs_from_cam).norm() / kAs;
  Vec3 r, v;
  orbit.at(got[0].t_gps_s, 0.0, r, v);
  const double du = frames.argumentOfLatitude(got[0].t_gps_s, r, v) - model.stateAt(want[0].t_gps_s).u_rad;
  std::printf("\n  EXT-008 %s: ground files vs truth pose: attitude %.2e\", u %.2e rad ", man.site.c_str(), diff, du);
  CHECK(diff < 1e-6);
  CHECK(std::fabs(du) < 1e-12);
  // The plan's roll is known only in the hold: the pose refuses instants outside it.
  CHECK_THROWS(std::out_of_range, plannedPose(orbit, *pm)(pm->t_centre_gps_s - 0.5 * pm->hold_s - 0.01, 0.0));
  std::system(("rm -rf " + dir).c_str());
}

// EXT-007: the scenario's gcp section: defaults off, values read, a bad field named.
TEST(Gcp, ScenarioGcpSection) {
  const std::string dir = tempDir();
  const std::string good = dir + "/good.json", bad = dir + "/bad.json";
  std::ofstream(good) << R"({"format": "lfe-scenario-1", "gcp": {"enabled": true, "points": 80, "noise_px": 0.5,
                            "outlier_rate": 0.05, "window_s": 3, "terrain_amplitude_m": 20}})";
  std::ofstream(bad) << R"({"format": "lfe-scenario-1", "gcp": {"points": 40.5}})";
  CHECK_FALSE(Scenario{}.gcp.enabled);
  const Scenario s = loadScenario(good);
  CHECK_TRUE(s.gcp.enabled);
  CHECK_EQUAL(80, s.gcp.points);
  DOUBLES_EQUAL(0.5, s.gcp.noise_px, 0.0);
  DOUBLES_EQUAL(0.05, s.gcp.outlier_rate, 0.0);
  DOUBLES_EQUAL(3.0, s.gcp.window_s, 0.0);
  DOUBLES_EQUAL(20.0, s.gcp.terrain_amplitude_m, 0.0);
  try {
    loadScenario(bad);
    FAIL("a non-integer gcp.points was accepted");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("bad.json': gcp.points") != std::string::npos);
  }
  std::system(("rm -rf " + dir).c_str());
}

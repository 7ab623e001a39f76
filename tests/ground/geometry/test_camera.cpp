// The push-broom camera (docs/design/camera.md, CAM-xxx): the direction-angle polynomial against a
// hand calculation, the raised-ellipsoid intersection against hand-computed nadir cases, the
// projection round trip across the swath at nadir and at 45 deg side swing with terrain up to
// 3650 m and a DEM, the GPS lever arm's shift, the default model's GSD and swath. The poses come
// from a simulator scenario (a test fixture). Frames: test_frames.cpp (CAM-003); the scenario
// file's camera.model section: tests/sim/world (CAM-007).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <erfa.h>
#include <erfam.h>
#include <unistd.h>

#include "geometry/geometry.hpp"
#include "geometry/camera.hpp"
#include "geometry/frames.hpp"
#include "world/scenario.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

using lfe::Mat3;
using lfe::Quat;
using lfe::Vec3;
using lfe::sim::CameraModel;
using lfe::sim::CameraPose;
using lfe::sim::CameraStatus;
using lfe::sim::GroundPoint;
using lfe::sim::ImagePoint;
using lfe::sim::PushbroomCamera;
constexpr double kDeg = lfe::sim::kDegHost;
constexpr double kStart = 1400000000.0;  // GPS s (2024-05-18)
constexpr double kT0 = kStart + 600.0;   // image epoch

// A short nadir scenario (no sites: no manoeuvres); its frames cover the start +/- 1 h.
lfe::sim::Scenario nadirScenario() {
  lfe::sim::Scenario s;
  s.t_start_gps_s = kStart;
  s.days = 0.02;
  return s;
}

// The truth pose with the body rolled about x by a fixed side swing on top.
lfe::sim::PoseFunction swung(const lfe::sim::ScenarioModel& m, double roll_rad) {
  const lfe::sim::PoseFunction truth = lfe::sim::truthPose(m);
  return [truth, roll_rad](double t0, double dt) {
    CameraPose p = truth(t0, dt);
    p.q_gcrs_from_body = p.q_gcrs_from_body * Quat(Eigen::AngleAxisd(roll_rad, Vec3::UnitX()));
    return p;
  };
}

// A camera standing still in ITRF at r_itrf, boresight towards -r_itrf, body = camera.
lfe::sim::PoseFunction fixedInItrf(const lfe::sim::EarthFrames& f, const Vec3& r_itrf) {
  return [&f, r_itrf](double t0, double dt) {
    const Mat3 R = f.itrfFromGcrs(t0, dt);
    const Vec3 r = R.transpose() * r_itrf;
    const Vec3 along = R.transpose() * r_itrf.cross(Vec3(0.0, 1.0, 0.0)).cross(r_itrf).normalized();
    return CameraPose{r, along, lfe::sim::nadirAttitude(r, along), Quat::Identity()};
  };
}

}  // namespace

TEST_GROUP(Camera){};

// CAM-001: the look direction of Wang et al. eq. 4 against a hand calculation, and the sample inversion.
TEST(Camera, LookDirectionPolynomialMatchesHandCalculation) {
  CameraModel m;
  m.detectors = 1000;
  m.psi_x_rad = {1e-3, -2e-6, 3e-10, -4e-14};
  m.psi_y_rad = {-0.01, 2e-5, 1e-9, 2e-13};
  m.gps_lever_arm_body_m = Vec3::Zero();
  const lfe::sim::EarthFrames f(kT0, kT0 + 10.0);
  const PushbroomCamera cam(m, fixedInItrf(f, Vec3(7e6, 0, 0)), f, kT0);
  // s = 500: psi_x = 1e-3 - 1e-3 + 7.5e-5 - 5e-6 = 7.0e-5; psi_y = -0.01 + 0.01 + 2.5e-4 + 2.5e-5
  // = 2.75e-4; d = (tan psi_x, tan psi_y, 1) / sqrt(1 + tan^2 psi_x + tan^2 psi_y), tan x = x + x^3/3:
  // 1 / |.| = 1 - (4.9e-9 + 7.5625e-8) / 2 = 0.9999999597375.
  DOUBLES_EQUAL(7.0e-5, cam.psiX(500.0), 1e-18);
  DOUBLES_EQUAL(2.75e-4, cam.psiY(500.0), 1e-18);
  const Vec3 d = cam.lookDirection(500.0);
  DOUBLES_EQUAL(6.999999729595836e-05, d.x(), 1e-17);
  DOUBLES_EQUAL(2.749999958601043e-04, d.y(), 1e-17);
  DOUBLES_EQUAL(0.9999999597375006, d.z(), 1e-15);
  for (double s = 0.0; s <= 999.0; s += 37.3) {
    double back = -1.0;
    CHECK(cam.sampleOf(cam.psiY(s), back) == CameraStatus::Ok);
    DOUBLES_EQUAL(s, back, 1e-9);
  }

  // The default model: 1.0204e-6 rad per detector at the centre, psi = 0 there, 2 px of cubic
  // distortion and a 1.5 px bow at the ends.
  const CameraModel dm;
  const PushbroomCamera dc(dm, fixedInItrf(f, Vec3(7e6, 0, 0)), f, kT0);
  const double ifov = lfe::sim::camera_defaults::kIfov_rad, c = 0.5 * (dm.detectors - 1);
  DOUBLES_EQUAL(1.0204e-6, ifov, 1e-10);
  DOUBLES_EQUAL(0.0, dc.psiY(c), 1e-17);
  DOUBLES_EQUAL(0.0, dc.psiX(c), 1e-17);
  DOUBLES_EQUAL(c * ifov + 2.0 * ifov, dc.psiY(dm.detectors - 1.0), 1e-15);
  DOUBLES_EQUAL(-(c * ifov + 2.0 * ifov), dc.psiY(0.0), 1e-15);
  DOUBLES_EQUAL((1.5 + 0.5) * ifov, dc.psiX(dm.detectors - 1.0), 1e-15);
  DOUBLES_EQUAL((1.5 - 0.5) * ifov, dc.psiX(0.0), 1e-15);
  for (double s = -100.0; s <= dm.detectors + 100.0; s += 977.7) {
    double back = 0.0;
    CHECK(dc.sampleOf(dc.psiY(s), back) == CameraStatus::Ok);
    DOUBLES_EQUAL(s, back, 1e-9);
  }
}

// CAM-002: straight down from altitude H over the equator and over a pole: the range is H - h.
TEST(Camera, RaisedEllipsoidNadirRangeIsExact) {
  const double a = lfe::sim::kWgs84A_m, b = lfe::sim::kWgs84B_m, H = 490e3;
  for (double h : {0.0, 500.0, 3650.0, -400.0}) {
    Vec3 hit;
    double range = 0.0;
    CHECK(lfe::sim::intersectRaisedEllipsoid(Vec3(a + H, 0, 0), Vec3(-1, 0, 0), h, hit, range));
    DOUBLES_EQUAL(H - h, range, 1e-8);
    CHECK((hit - Vec3(a + h, 0, 0)).norm() < 1e-8);
    CHECK(lfe::sim::intersectRaisedEllipsoid(Vec3(0, 0, b + H), Vec3(0, 0, -1), h, hit, range));
    DOUBLES_EQUAL(H - h, range, 1e-8);
    CHECK((hit - Vec3(0, 0, b + h)).norm() < 1e-8);
    CHECK(lfe::sim::intersectRaisedEllipsoid(Vec3(0, 0, -(b + H)), Vec3(0, 0, 1), h, hit, range));
    DOUBLES_EQUAL(H - h, range, 1e-8);
  }
  Vec3 hit;
  double range = 0.0;
  CHECK_FALSE(lfe::sim::intersectRaisedEllipsoid(Vec3(a + 490e3, 0, 0), Vec3(1, 0, 0), 0.0, hit, range));  // away
  CHECK_FALSE(lfe::sim::intersectRaisedEllipsoid(Vec3(a + 490e3, 0, 0), Vec3(0, 1, 0), 0.0, hit, range));  // misses
  CHECK_FALSE(lfe::sim::intersectRaisedEllipsoid(Vec3(a - 10.0, 0, 0), Vec3(-1, 0, 0), 0.0, hit, range));  // inside

  // Through the camera: the centre detector of a camera 490 km above the equator (lever arm zero)
  // looks straight down; geodetic height h and latitude 0 come back.
  CameraModel m;
  m.gps_lever_arm_body_m = Vec3::Zero();
  const lfe::sim::EarthFrames f(kT0, kT0 + 10.0);
  const PushbroomCamera cam(m, fixedInItrf(f, Vec3(a + H, 0, 0)), f, kT0);
  for (double h : {0.0, 3650.0}) {
    GroundPoint g;
    CHECK(cam.locate(0.0, 0.5 * (m.detectors - 1), h, g) == CameraStatus::Ok);
    DOUBLES_EQUAL(H - h, g.range_m, 1e-6);
    DOUBLES_EQUAL(h, g.h_m, 1e-6);
    DOUBLES_EQUAL(0.0, g.lat_rad, 1e-12);
  }
}

namespace {

struct RoundTrip {
  double worst_m = 0.0, worst_line = 0.0, worst_sample = 0.0;
  int points = 0, max_time_iterations = 0, max_height_iterations = 0;
};

// Ground points at height h (from geodetic coordinates, so independent of the inverse's own
// accuracy) -> project -> locate at the same height: the distance to the point.
void roundTrip(const PushbroomCamera& cam, const lfe::sim::HeightFunction& height, RoundTrip& r) {
  const int n = cam.model().detectors;
  for (double line : {-30000.0, 0.0, 12345.6, 70000.0}) {
    for (int k = 0; k <= 15; ++k) {
      const double sample = (n - 1) * k / 15.0 + (k % 3) * 0.37 - (k == 15 ? 1.2 : 0.0);
      GroundPoint g;
      CHECK(cam.locate(line, sample, height, g) == CameraStatus::Ok);
      const Vec3 X = lfe::sim::geodeticToItrf(g.lat_rad, g.lon_rad, height(g.lat_rad, g.lon_rad));
      ImagePoint ip;
      CHECK(cam.project(X, ip, line + 2000.0 * (k - 7)) == CameraStatus::Ok);
      CHECK(ip.inside(n));
      GroundPoint back;
      CHECK(cam.locate(ip.line, ip.sample, height, back) == CameraStatus::Ok);
      r.worst_m = std::max(r.worst_m, (back.itrf_m - X).norm());
      r.worst_line = std::max(r.worst_line, std::fabs(ip.line - line));
      r.worst_sample = std::max(r.worst_sample, std::fabs(ip.sample - sample));
      r.max_time_iterations = std::max(r.max_time_iterations, ip.iterations);
      r.max_height_iterations = std::max(r.max_height_iterations, back.iterations);
      ++r.points;
    }
  }
}

}  // namespace

// CAM-004: ground -> (line, sample) -> line of sight -> ground at the same height within 1 mm,
// across the swath, at nadir and at 45 deg side swing, heights 0, 500 and 3650 m and a DEM.
TEST(Camera, ProjectionRoundTripWithinOneMillimetre) {
  const lfe::sim::ScenarioModel model(nadirScenario());
  const lfe::sim::HeightFunction dem = [](double lat, double lon) {
    return 3650.0 + 300.0 * std::sin(900.0 * lat) * std::cos(700.0 * lon);  // slopes up to 5%
  };
  for (double swing_deg : {0.0, 45.0}) {
    const PushbroomCamera cam(CameraModel{}, swung(model, swing_deg * kDeg), model.frames(), kT0);
    RoundTrip r;
    for (double h : {0.0, 500.0, 3650.0}) roundTrip(cam, [h](double, double) { return h; }, r);
    RoundTrip rd;
    roundTrip(cam, dem, rd);
    std::printf("\nCAM-004 swing %2.0f deg: %d points at 0/500/3650 m: worst %.2e m, |d line| %.1e, "
                "|d sample| %.1e, <= %d time / %d height iterations; DEM: %d points worst %.2e m, <= %d height iterations",
                swing_deg, r.points, r.worst_m, r.worst_line, r.worst_sample, r.max_time_iterations,
                r.max_height_iterations, rd.points, rd.worst_m, rd.max_height_iterations);
    CHECK(r.worst_m <= 1e-3);
    CHECK(rd.worst_m <= 1e-3);
    CHECK(r.worst_line < 1e-5 && r.worst_sample < 1e-5);
  }

  // The scenario's own side swing, in the middle of a slew (roll rate about 1.5 deg/s).
  lfe::sim::Scenario pl = lfe::sim::loadScenario(std::string(LFE_SOURCE_DIR) + "/sim/scenarios/paper-like.json");
  pl.days = 1.0;
  const lfe::sim::ScenarioModel swinging(pl);
  CHECK(!swinging.manoeuvres().empty());
  const lfe::sim::Manoeuvre& mv = swinging.manoeuvres().front();
  const double t_slew = 0.5 * (mv.t_begin_s + (mv.t_centre_gps_s - 0.5 * pl.swing_hold_s));
  const PushbroomCamera slewing(CameraModel{}, lfe::sim::truthPose(swinging), swinging.frames(), t_slew);
  const double roll_rate = (swinging.stateAt(t_slew, 0.01).roll_rad - swinging.stateAt(t_slew, -0.01).roll_rad) / 0.02;
  RoundTrip rs;
  roundTrip(slewing, [](double, double) { return 800.0; }, rs);
  std::printf("\nCAM-004 %s slew (roll %.1f deg, %.2f deg/s): %d points at 800 m: worst %.2e m, |d line| %.1e, "
              "|d sample| %.1e\n", mv.site.c_str(), swinging.stateAt(t_slew).roll_rad / kDeg, roll_rate / kDeg,
              rs.points, rs.worst_m, rs.worst_line, rs.worst_sample);
  CHECK(std::fabs(roll_rate) > 0.5 * kDeg);
  CHECK(rs.worst_m <= 1e-3);
  CHECK(rs.worst_line < 1e-5 && rs.worst_sample < 1e-5);

  // From a guess a minute away (424,000 lines), and a point behind the camera.
  const PushbroomCamera cam(CameraModel{}, lfe::sim::truthPose(model), model.frames(), kT0);
  GroundPoint g;
  CHECK(cam.locate(50000.0, 20000.0, 0.0, g) == CameraStatus::Ok);
  for (double guess : {50000.0 - 60.0 * 14140.0, 50000.0 + 60.0 * 14140.0}) {
    ImagePoint ip;
    CHECK(cam.project(g.itrf_m, ip, guess) == CameraStatus::Ok);
    DOUBLES_EQUAL(50000.0, ip.line, 1e-5);
    DOUBLES_EQUAL(20000.0, ip.sample, 1e-5);
  }
  ImagePoint ip;
  const CameraStatus hidden = cam.project(-g.itrf_m, ip, 50000.0);
  CHECK_TEXT(hidden == CameraStatus::BelowHorizon, lfe::sim::cameraStatusName(hidden));  // the antipode
}

// CAM-005: the GPS lever arm moves the perspective centre by -R_itrf_from_body * arm; the ground
// point of a line of sight moves by that shift slid along the line of sight onto the surface.
TEST(Camera, LeverArmShiftsTheGroundPointAsExpected) {
  const lfe::sim::ScenarioModel model(nadirScenario());
  for (double swing_deg : {0.0, 45.0}) {
    const lfe::sim::PoseFunction pose = swung(model, swing_deg * kDeg);
    CameraModel with, without;
    without.gps_lever_arm_body_m = Vec3::Zero();
    const PushbroomCamera a(with, pose, model.frames(), kT0), b(without, pose, model.frames(), kT0);
    double worst = 0.0;
    for (double sample : {0.0, 15000.0, 29999.0}) {
      GroundPoint ga, gb;
      CHECK(a.locate(1000.0, sample, 3650.0, ga) == CameraStatus::Ok);
      CHECK(b.locate(1000.0, sample, 3650.0, gb) == CameraStatus::Ok);
      const lfe::sim::LineGeometry geo = a.lineGeometry(1000.0);
      const Mat3 R_itrf_from_body = geo.R_itrf_from_gcrs * geo.pose.q_gcrs_from_body.toRotationMatrix();
      const Vec3 delta = -R_itrf_from_body * with.gps_lever_arm_body_m;
      CHECK((geo.centre_itrf_m - b.lineGeometry(1000.0).centre_itrf_m - delta).norm() < 1e-8);
      const Vec3 u = geo.R_itrf_from_cam * a.lookDirection(sample);
      const Vec3 n(std::cos(gb.lat_rad) * std::cos(gb.lon_rad), std::cos(gb.lat_rad) * std::sin(gb.lon_rad),
                   std::sin(gb.lat_rad));
      const Vec3 expect = delta - u * (delta.dot(n) / u.dot(n));
      worst = std::max(worst, (ga.itrf_m - gb.itrf_m - expect).norm());
      if (sample == 15000.0) {
        std::printf("\nCAM-005 swing %2.0f deg: ground shift %.4f m (expected %.4f m)", swing_deg,
                    (ga.itrf_m - gb.itrf_m).norm(), expect.norm());
      }
      // Forward: a sees X where b sees X - delta (the centres differ by delta; its change over the
      // ~1 line between the two times is below 1e-8 m).
      ImagePoint pa, pb, p0;
      CHECK(a.project(gb.itrf_m, pa, 1000.0) == CameraStatus::Ok);
      CHECK(b.project(gb.itrf_m - delta, pb, 1000.0) == CameraStatus::Ok);
      CHECK(b.project(gb.itrf_m, p0, 1000.0) == CameraStatus::Ok);
      DOUBLES_EQUAL(pb.line, pa.line, 1e-6);
      DOUBLES_EQUAL(pb.sample, pa.sample, 1e-6);
      if (sample == 15000.0) {
        std::printf(" forward: d sample %+.4f, d line %+.4f", pa.sample - p0.sample, pa.line - p0.line);
      }
    }
    CHECK(worst < 1e-5);
  }
  std::printf("\n");
}

// CAM-006: the default model gives Wang et al.'s 0.5 m GSD and a ~15 km swath at nadir from 490 km;
// the truth's camera frame is the body frame within the deformation's arcseconds.
TEST(Camera, DefaultModelGsdAndSwath) {
  const lfe::sim::ScenarioModel model(nadirScenario());  // at the start: over the equator, 490 km up
  const PushbroomCamera cam(CameraModel{}, lfe::sim::truthPose(model), model.frames(), kStart);
  GroundPoint c, across, along, first, last;
  CHECK(cam.locate(0.0, 15000.0, 0.0, c) == CameraStatus::Ok);
  CHECK(cam.locate(0.0, 15001.0, 0.0, across) == CameraStatus::Ok);
  CHECK(cam.locate(1.0, 15000.0, 0.0, along) == CameraStatus::Ok);
  CHECK(cam.locate(0.0, 0.0, 0.0, first) == CameraStatus::Ok);
  CHECK(cam.locate(0.0, 29999.0, 0.0, last) == CameraStatus::Ok);
  const double gsd_across = (across.itrf_m - c.itrf_m).norm(), gsd_along = (along.itrf_m - c.itrf_m).norm();
  const double swath = (last.itrf_m - first.itrf_m).norm();
  std::printf("\nCAM-006 nadir: range %.1f m, GSD across %.4f m, along %.4f m, swath %.1f m\n", c.range_m,
              gsd_across, gsd_along, swath);
  DOUBLES_EQUAL(490e3, c.range_m, 100.0);
  DOUBLES_EQUAL(0.5, gsd_across, 0.005);
  DOUBLES_EQUAL(0.5, gsd_along, 0.005);
  DOUBLES_EQUAL(15.0e3, swath, 0.1e3);
  const CameraPose p = lfe::sim::truthPose(model)(kStart, 0.0);
  CHECK(p.q_body_from_cam.angularDistance(Quat::Identity()) < 100.0 * lfe::sim::kArcsecHost);
}

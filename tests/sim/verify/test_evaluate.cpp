// Positioning evaluation (docs/design/positioning.md, POS-xxx): the geometry on hand-made cases
// (a known pitch or roll of the camera moves the ground along or across the track by range x angle),
// a board attitude equal to the truth gives 0 m, GPS noise per scene, and the scene passes of a
// scenario. The board pose itself: tests/ground/inversion (POS-004, POS-005).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "geometry/geometry.hpp"
#include "inversion/board_pose.hpp"
#include "math/rotation.hpp"
#include "replay/replay.hpp"
#include "support/board_rows.hpp"
#include "verify/evaluate.hpp"
#include "world/scenario.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

using lfe::Quat;
using lfe::Vec3;
using lfe::sim::CameraPose;
using lfe::sim::PoseFunction;
constexpr double kAs = lfe::sim::kArcsecHost;
constexpr double kStart = 1400000000.0;  // GPS s (2024-05-17 16:53 UTC)
constexpr double kScene = kStart + 10.0; // scene centre of the nadir cases

// A nadir scenario without sites, the start at argument of latitude u0. kNorth puts the scene
// centre at u = 90 deg, the orbit's northern extreme, where the ground track runs parallel to the
// GCRS velocity (no crab angle): 10 s at the mean motion 360 deg / 5665 s before it.
constexpr double kNorth = 90.0 - 10.0 * 0.063553;
lfe::sim::Scenario nadirScenario(double u0_deg) {
  lfe::sim::Scenario s;
  s.t_start_gps_s = kStart;
  s.days = 0.02;
  s.u0_deg = u0_deg;
  return s;
}

// The truth with the camera turned about its own axis by angle_rad.
PoseFunction turned(const PoseFunction& truth, const Vec3& axis, double angle_rad) {
  return [truth, axis, angle_rad](double t0, double dt) {
    CameraPose p = truth(t0, dt);
    p.q_body_from_cam = p.q_body_from_cam * Quat(Eigen::AngleAxisd(angle_rad, axis));
    return p;
  };
}

lfe::sim::HeightFunction flat() {
  return [](double, double) { return 0.0; };
}

lfe::sim::SceneGrid grid(double t_centre) {
  lfe::sim::SceneGrid g;
  g.t_centre_gps_s = t_centre;
  return g;
}

// Range from the perspective centre to the scene centre's true ground point (flat, h = 0).
double centreRange(const lfe::sim::ScenarioModel& m, const PoseFunction& truth, double t_centre) {
  const lfe::sim::CameraModel& cam = m.scenario().camera_model;
  const lfe::sim::SceneGrid g = grid(t_centre);
  const lfe::sim::PushbroomCamera c(cam, truth, m.frames(), t_centre - 0.5 * (g.lines - 1) / cam.line_rate_hz);
  lfe::sim::GroundPoint gp;
  CHECK(c.locate(0.5 * (g.lines - 1), 0.5 * (cam.detectors - 1), 0.0, gp) == lfe::sim::CameraStatus::Ok);
  return gp.range_m;
}

using lfe::test::boardRows;

}  // namespace

TEST_GROUP(Evaluate){};

namespace {

// The scene at the orbit's northern extreme with the camera turned by 10" about its axis: the
// positioning error, and the range x 10" it should be.
lfe::sim::ScenePositioning northSceneTurned(const Vec3& axis, double& expected_m) {
  const lfe::sim::ScenarioModel m(nadirScenario(kNorth));
  const PoseFunction truth = lfe::sim::truthPose(m);
  expected_m = centreRange(m, truth, kScene) * 10.0 * kAs;
  return lfe::sim::scenePositioning(m.scenario().camera_model, m.frames(), truth, turned(truth, axis, 10.0 * kAs),
                                    flat(), grid(kScene));
}

}  // namespace

// POS-001: the camera pitched by 10" (about camera y, forward) at nadir moves every ground point
// along the track by range x 10" (first order exact; the swath's ends and the Earth's curvature
// change it by < 1e-3): mdx = accuracy = mean dx = range x 10", mdy < 1 cm.
TEST(Evaluate, PitchMovesTheGroundAlongTrack) {
  double expected = 0.0;
  const auto r = northSceneTurned(Vec3::UnitY(), expected);
  std::printf("\nPOS-001 pitch 10\": range %.1f m, expected %.4f m: accuracy %.4f, mdx %.4f, mdy %.5f m, mean dx %+.4f m",
              expected / (10.0 * kAs), expected, r.accuracy_m, r.mdx_m, r.mdy_m, r.mean_dx_m);
  CHECK_EQUAL(121, r.points);
  DOUBLES_EQUAL(expected, r.accuracy_m, 1e-3 * expected);
  DOUBLES_EQUAL(expected, r.mdx_m, 1e-3 * expected);
  DOUBLES_EQUAL(expected, r.mean_dx_m, 1e-3 * expected);
  DOUBLES_EQUAL(0.0, r.mdy_m, 0.01);
}

// POS-001: a roll of 10" (about camera x) moves the ground across the track (towards -y of the
// camera, the left of the track: +across = up x along): mdy = mean dy = range x 10", mdx < 1 cm.
TEST(Evaluate, RollMovesTheGroundAcrossTrack) {
  double expected = 0.0;
  const auto r = northSceneTurned(Vec3::UnitX(), expected);
  std::printf("\nPOS-001 roll 10\": expected %.4f m: accuracy %.4f, mdx %.5f, mdy %.4f m, mean dy %+.4f m", expected,
              r.accuracy_m, r.mdx_m, r.mdy_m, r.mean_dy_m);
  DOUBLES_EQUAL(expected, r.accuracy_m, 1e-3 * expected);
  DOUBLES_EQUAL(expected, r.mdy_m, 1e-3 * expected);
  DOUBLES_EQUAL(expected, r.mean_dy_m, 1e-3 * expected);
  DOUBLES_EQUAL(0.0, r.mdx_m, 0.01);
}

// POS-001: at the equator from 490 km a 10" pitch is 490 km x 4.848e-5 = 23.76 m on the ground
// (Wang et al.'s 2.38 m per arcsecond). The track axes there are turned from the camera's by the
// Earth's rotation (crab angle, a few degrees), so the 23.76 m split into mdx and some mdy, with
// mdx^2 + mdy^2 = accuracy^2 (Wang et al.'s Tables: 86.196^2 = 85.428^2 + 11.476^2).
TEST(Evaluate, TenArcsecondsAtNadirFrom490kmIs23Point76Metres) {
  const lfe::sim::ScenarioModel m(nadirScenario(0.0));
  const PoseFunction truth = lfe::sim::truthPose(m);
  const auto r = lfe::sim::scenePositioning(m.scenario().camera_model, m.frames(), truth,
                                            turned(truth, Vec3::UnitY(), 10.0 * kAs), flat(), grid(kScene));
  std::printf("\nPOS-001 equator pitch 10\": accuracy %.4f m, mdx %.4f, mdy %.4f m", r.accuracy_m, r.mdx_m, r.mdy_m);
  DOUBLES_EQUAL(23.76, r.accuracy_m, 0.03);
  DOUBLES_EQUAL(r.accuracy_m * r.accuracy_m, r.mdx_m * r.mdx_m + r.mdy_m * r.mdy_m, 1e-9);
  CHECK(r.mdx_m > 23.5 && r.mdy_m > 0.5 && r.mdy_m < 2.5);  // crab angle between 1 and 6 deg
}

// POS-002: the track axes are horizontal, unit and orthogonal, along follows the velocity,
// across = up x along.
TEST(Evaluate, TrackAxesFromTheGroundVelocity) {
  const Vec3 centre = lfe::sim::geodeticToItrf(0.0, 0.0, 0.0);  // up = +x
  Vec3 along, across;
  lfe::sim::trackAxes(centre, Vec3(-300.0, 100.0, 7000.0), along, across);
  DOUBLES_EQUAL(0.0, along.x(), 1e-15);
  DOUBLES_EQUAL(1.0, along.norm(), 1e-15);
  DOUBLES_EQUAL(100.0 / std::hypot(100.0, 7000.0), along.y(), 1e-15);
  DOUBLES_EQUAL(0.0, along.dot(across), 1e-15);
  DOUBLES_EQUAL(-7000.0 / std::hypot(100.0, 7000.0), across.y(), 1e-15);  // up x north = west
}

// POS-003: a replay CSV holding the truth's camera attitude (the replay's own CSV writer, decimal
// and --hex) gives 0 m over a real side-swing pass of the paper-like scenario, on the site's terrain,
// to below 1 mm (the board pose turns the 1.3 m GPS lever arm with the camera attitude, tens of
// arcseconds from the body's: 0.2 mm); the pass is found, named and timed.
TEST(Evaluate, BoardEqualToTruthGivesZero) {
  lfe::sim::Scenario s = lfe::sim::loadScenario(std::string(LFE_SOURCE_DIR) + "/sim/scenarios/paper-like.json");
  s.days = 1.0;
  const lfe::sim::ScenarioModel m(s);
  const auto passes = lfe::sim::scenePasses(m, {1});
  CHECK(!passes.empty());
  const auto pass = passes.front();
  const PoseFunction truth = lfe::sim::truthPose(m);
  for (bool hex : {false, true}) {
    char path[] = "/tmp/lfe-eval-XXXXXX";
    const int fd = mkstemp(path);
    CHECK(fd >= 0);
    close(fd);
    {
      std::ofstream f(path);
      f << lfe::sim::csvHeader(hex);
      for (const auto& row : boardRows(truth, std::floor(pass.t_centre_gps_s) - 3.0, std::floor(pass.t_centre_gps_s) + 3.0)) {
        lfe::CycleOutput o{};
        o.t_s = row.t_gps_s;
        o.q_j2000_from_cam = lfe::math::toWire(row.q_j2000_from_cam);
        o.flags = row.flags;
        f << lfe::sim::csvRow(o, hex);
      }
    }
    const auto att = lfe::sim::BoardAttitude::fromReplayCsv(path);
    std::remove(path);
    lfe::sim::EvaluateOptions opt;
    opt.grid.grid_lines = opt.grid.grid_samples = 5;
    const auto r = lfe::sim::evaluatePositioning(m, {pass}, lfe::sim::boardPose(att, truth),
                                                 lfe::sim::boardPose(att, truth), opt);
    CHECK_EQUAL(1u, r.scenes.size());
    CHECK_TRUE(r.scenes[0].has_before && r.scenes[0].has_after);
    STRCMP_EQUAL(pass.site.c_str(), r.scenes[0].site.c_str());
    std::printf("\nPOS-003 %s %s (%s): board = truth: %.2e m", pass.site.c_str(), r.scenes[0].time_utc.c_str(),
                hex ? "hex" : "decimal", r.scenes[0].before.accuracy_m);
    CHECK(r.scenes[0].before.accuracy_m < 1e-3);
    CHECK(r.mean_after_m < 1e-3);
    CHECK_EQUAL(16u, r.scenes[0].time_utc.size());  // "YYYY-MM-DD HH:MM"
  }
}

// POS-008: --gps-noise: one GPS offset per scene, N(0, sigma) per axis, the same before and after
// and whichever passes are asked for together (seeded by the scene's time); with the true attitude
// the error is that offset's, a few metres for sigma = 3 m.
TEST(Evaluate, GpsNoiseIsOneOffsetPerSceneSeededByItsTime) {
  lfe::sim::Scenario s = lfe::sim::loadScenario(std::string(LFE_SOURCE_DIR) + "/sim/scenarios/paper-like.json");
  s.days = 1.0;
  const lfe::sim::ScenarioModel m(s);
  const auto passes = lfe::sim::scenePasses(m, {1});
  CHECK(passes.size() >= 2);
  const PoseFunction truth = lfe::sim::truthPose(m);
  lfe::sim::EvaluateOptions opt;
  opt.grid.grid_lines = opt.grid.grid_samples = 3;
  opt.gps_sigma_m = 3.0;
  opt.seed = s.seed;
  const auto both = lfe::sim::evaluatePositioning(m, passes, truth, truth, opt);
  const auto second = lfe::sim::evaluatePositioning(m, {passes[1]}, truth, PoseFunction(), opt);
  CHECK(!second.has_after);
  DOUBLES_EQUAL(both.scenes[1].before.accuracy_m, second.scenes[0].before.accuracy_m, 0.0);
  for (const auto& sc : both.scenes) {
    DOUBLES_EQUAL(sc.before.accuracy_m, sc.after.accuracy_m, 0.0);
    CHECK(sc.before.accuracy_m > 0.01 && sc.before.accuracy_m < 20.0);
  }
  CHECK(both.scenes[0].before.accuracy_m != both.scenes[1].before.accuracy_m);
}

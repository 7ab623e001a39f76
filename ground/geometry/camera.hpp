// Push-broom camera of Wang et al.'s rigorous imaging model (Wang et al. 2017, section 2.3, eq. 4-5):
// detector direction angles psi_x(s), psi_y(s) as cubics in the detector index s, the GPS antenna
// eccentricity, the installation q_body_from_cam, the line timing; forward projection of an ITRF
// ground point to (line, sample) and the inverse, a line of sight from (line, sample) onto the
// WGS84 ellipsoid raised by a height or a DEM. Frames through ERFA (geometry/frames).
// Design, conventions and measured figures: docs/design/camera.md (CAM-xxx).
//
// Frames: camera x along the detector line's normal (along track when q_body_from_cam ~ I),
// y along the detector line (cross track), z the boresight (nadir). Detector s looks along
//   d_cam(s) = (tan psi_x(s), tan psi_y(s), 1) / |.|                               (Wang et al. eq. 4)
// Time: a line index is a time, line = (t - t0) * line_rate (line 0 at the image epoch t0, integer
// lines are pixel centres). Times reach the pose provider as (t0, dt) with dt = line / line_rate
// kept apart: a GPS time near 1.4e9 s has a 0.24 us ulp, 1.8 mm of orbit.
#pragma once

#include <array>
#include <functional>
#include <string>

#include "common/eigen.hpp"
#include "geometry/frames.hpp"

namespace lfe::sim {

// Coefficients of a polynomial in x - centre expanded to one in x (both c0 + c1 x + c2 x^2 + c3 x^3).
constexpr std::array<double, 4> cubicFromCentred(const std::array<double, 4>& c, double centre) {
  return {c[0] - c[1] * centre + c[2] * centre * centre - c[3] * centre * centre * centre,
          c[1] - 2.0 * c[2] * centre + 3.0 * c[3] * centre * centre, c[2] - 3.0 * c[3] * centre, c[3]};
}

// Defaults: Wang et al.'s satellite, 0.5 m GSD pan at 490 km nadir.
namespace camera_defaults {
constexpr double kFocalLength_m = 9.8;
constexpr double kPixelPitch_m = 10e-6;
constexpr double kIfov_rad = kPixelPitch_m / kFocalLength_m;  // 1.0204e-6 rad: 0.5 m at 490 km
constexpr int kDetectors = 30000;                              // 30.6 mrad field, ~15 km swath
constexpr double kCentre = 0.5 * (kDetectors - 1);             // psi_y = 0 here
// Distortion at the ends of the line, in pixels: psi_y cubic +2 px (pincushion-like), psi_x a bow of
// 1.5 px and a 0.5 px rotation of the line about the boresight.
constexpr double kCubicEdgePx = 2.0, kBowEdgePx = 1.5, kRotationEdgePx = 0.5;
constexpr std::array<double, 4> kPsiX = cubicFromCentred(
    {0.0, kRotationEdgePx * kIfov_rad / kCentre, kBowEdgePx * kIfov_rad / (kCentre * kCentre), 0.0}, kCentre);
constexpr std::array<double, 4> kPsiY = cubicFromCentred(
    {0.0, kIfov_rad, 0.0, kCubicEdgePx * kIfov_rad / (kCentre * kCentre * kCentre)}, kCentre);
}  // namespace camera_defaults

// The camera's parameters (scenario file: camera.model, docs/icd/scenario-file.md).
struct CameraModel {
  int detectors = camera_defaults::kDetectors;  // s = 0 .. detectors - 1
  double line_rate_hz = 14140.0;                // 7.07 km/s ground speed at 490 km / 0.5 m
  // psi(s) = c[0] + c[1] s + c[2] s^2 + c[3] s^3 [rad] (Wang et al. eq. 4, s the detector index).
  std::array<double, 4> psi_x_rad = camera_defaults::kPsiX;  // about camera y: along the track
  std::array<double, 4> psi_y_rad = camera_defaults::kPsiY;  // about camera x: across it
  // GPS antenna phase centre minus the camera's perspective centre, body frame [m]. Wang et al.'s
  // eccentricity B of eq. 4 (perspective centre minus antenna) is its negative.
  Vec3 gps_lever_arm_body_m = Vec3(0.5, 0.2, -1.2);
};

// Empty if the model is usable, else the field and the reason: detectors 1..200000, line rate
// 1..1e6 Hz, finite coefficients, |psi| <= 0.5 rad and psi_y strictly increasing on
// [0, detectors - 1] (so a sample inverts uniquely), |lever arm| <= 20 m per axis.
std::string checkCameraModel(const CameraModel& model);

// What the orbit and attitude source gives at GPS time t_epoch_gps_s + dt_s.
struct CameraPose {
  Vec3 r_antenna_gcrs_m;   // GPS antenna phase centre, GCRS ("J2000") [m]
  Vec3 v_gcrs_m_s;         // its velocity, GCRS [m/s]
  Quat q_gcrs_from_body;   // body attitude
  Quat q_body_from_cam;    // camera installation (truth: with its orbit-periodic motion)
};
// A pose source: the simulator's truth (sim/world/scenario.hpp truthPose), the board's attitude
// with a position source (inversion/board_pose.hpp), or the ground's orbit file and plan.
using PoseFunction = std::function<CameraPose(double t_epoch_gps_s, double dt_s)>;

// Terrain height above the WGS84 ellipsoid [m] at geodetic latitude, longitude [rad].
using HeightFunction = std::function<double(double lat_rad, double lon_rad)>;

enum class CameraStatus {
  Ok,
  BehindCamera,    // the point is not in front of the camera (z_cam <= 0) at the found time
  BelowHorizon,    // the camera is below the point's horizon (the Earth hides the point)
  NotConverged,    // an iteration did not meet its tolerance within its bound
  NoIntersection,  // the line of sight misses the (raised) ellipsoid
};
const char* cameraStatusName(CameraStatus s);

// The line of sight p + lambda u (lambda >= 0) against the ellipsoid with semi-axes a + h, a + h,
// b + h (WGS84 a, b): the nearer intersection, range = lambda (u unit). False if it misses or
// lies behind p.
bool intersectRaisedEllipsoid(const Vec3& p_itrf_m, const Vec3& u_itrf, double h_m, Vec3& hit_itrf_m,
                              double& range_m);

struct ImagePoint {
  double line = 0.0;    // (t - t0) * line_rate
  double sample = 0.0;  // detector index s (continuous)
  int iterations = 0;   // time iterations
  bool inside(int detectors) const { return sample >= -0.5 && sample <= detectors - 0.5; }
};

struct GroundPoint {
  Vec3 itrf_m = Vec3::Zero();
  double lat_rad = 0.0, lon_rad = 0.0, h_m = 0.0;  // WGS84 geodetic of itrf_m
  double range_m = 0.0;                            // perspective centre -> point
  int iterations = 0;                              // height iterations
};

// The geometry of one line: what the attitude inversion (Wang et al. eq. 5) needs per line.
struct LineGeometry {
  double dt_s;                // since the image epoch
  CameraPose pose;
  Mat3 R_itrf_from_gcrs;
  Vec3 centre_gcrs_m;         // perspective centre = antenna - R_gcrs_from_body * lever arm
  Vec3 centre_itrf_m;
  Mat3 R_gcrs_from_cam;
  Mat3 R_itrf_from_cam;
};

class PushbroomCamera {
 public:
  // Throws std::invalid_argument if checkCameraModel fails. frames must cover the image's times
  // and outlive the camera.
  PushbroomCamera(const CameraModel& model, PoseFunction pose, const EarthFrames& frames,
                  double t0_gps_s);

  // Direction angles and their s-derivatives [rad], look direction (unit, camera frame).
  double psiX(double s) const;
  double psiY(double s) const;
  Vec3 lookDirection(double s) const;
  // The sample whose psi_y is psi_y_rad (Newton from the linear guess, |ds| < 1e-9 px).
  CameraStatus sampleOf(double psi_y_rad, double& s) const;

  LineGeometry lineGeometry(double line) const;
  LineGeometry geometryAt(double dt_s) const;

  // Forward: the (line, sample) that images ground_itrf_m. Iterates on the time (secant method)
  // until the point lies on the line's look surface, atan2(x, z) = psi_x(s) with s from
  // atan2(y, z) = psi_y(s), to |d line| < 1e-6 (0.5 um on the ground); line_guess starts it
  // (converges from guesses a minute off, docs/design/camera.md). A point found behind the camera
  // or below the horizon (camera under the plane tangent to the ellipsoid through it) is refused.
  CameraStatus project(const Vec3& ground_itrf_m, ImagePoint& out, double line_guess = 0.0) const;

  // Inverse: the line of sight of (line, sample) onto the ellipsoid raised by a fixed height, or by
  // height(lat, lon) iterated to |h - height(lat, lon)| < 1e-7 m.
  CameraStatus locate(double line, double sample, double height_m, GroundPoint& out) const;
  CameraStatus locate(double line, double sample, const HeightFunction& height, GroundPoint& out) const;

  const CameraModel& model() const { return model_; }
  double t0() const { return t0_; }

 private:
  double dPsiY(double s) const;
  // Time-iteration residual at dt: atan2(x, z) - psi_x(s) [rad], s from psi_y; false if s fails.
  bool residual(const Vec3& ground_itrf_m, double dt_s, double& g, double& s, Vec3& centre_itrf_m,
                double& z_cam) const;

  CameraModel model_;
  PoseFunction pose_;
  const EarthFrames& frames_;
  double t0_;
};

}  // namespace lfe::sim

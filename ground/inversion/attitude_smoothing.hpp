// Ground attitude smoothing for image processing (docs/design/positioning.md "Attitude smoothing",
// POS-009..011). Ground processing does not project an image with the raw per-cycle star-tracker
// attitude: it builds the scene's attitude model from the attitude product over a window. Here:
// the board's camera attitude is expressed in the orbit (nadir) frame of the precise orbit (the
// position source's state), delta(t) = q_orbit(t)^-1 q_board(t); during the side-swing hold that
// rotation is constant up to the slow thermal deformation, so a low-order polynomial per axis of
// its rotation vector (about the centre sample's delta) over the window gives the scene's
// attitude: q(t) = q_orbit(t) delta_c Exp(p(t)). Applied identically before and after a table.
#pragma once

#include <memory>
#include <vector>

#include "common/eigen.hpp"
#include "geometry/camera.hpp"

namespace lfe::sim {

struct SmoothingOptions {
  double window_s = 0.0;  // length of the window centred on the scene; 0: no smoothing
  int degree = 1;         // polynomial degree per axis
  double step_s = 0.1;    // sample spacing (the board's cycle)
};

// The smoothed attitude over one window. Throws BoardAttitudeUnavailable (board_pose.hpp) when
// fewer than 5 (degree + 1) samples of the window have an attitude or none covers the centre.
class SmoothedAttitude {
 public:
  SmoothedAttitude(const PoseFunction& board, double t_centre_gps_s, const SmoothingOptions& o);
  // q_gcrs_from_cam at t_centre + tau_s, with the orbit frame of orbit's state at that time.
  Quat at(const CameraPose& orbit, double tau_s) const;
  int samples() const { return samples_; }
  const Vec3& residualRmsArcsec() const { return rms_arcsec_; }  // of the fit, per camera axis x, y, z

 private:
  double half_;  // [s] half the window: tau is scaled by it
  Quat delta_c_;
  std::vector<Vec3> coef_;  // per power of x = tau / half
  int samples_ = 0;
  Vec3 rms_arcsec_ = Vec3::Zero();
};

// The smoothing window for a side-swing pass whose roll is held for hold_s: asked_s when given
// (>= 0), else the hold less 1 s at each end (docs/design/positioning.md "Attitude smoothing");
// 0 with off. Throws std::runtime_error when asked_s is longer than the hold: the attitude is not
// smooth across the slew.
double smoothingWindow(double hold_s, double asked_s, bool off);

// A pose with position's antenna position and velocity (the precise orbit, the board pose's own
// source) and the window's smoothed camera attitude (q_body_from_cam the identity, as boardPose).
PoseFunction smoothedPose(const PoseFunction& board, PoseFunction position, double t_centre_gps_s,
                          const SmoothingOptions& o);

}  // namespace lfe::sim

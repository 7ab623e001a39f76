// Camera attitude from calibration-field control points (Wang et al. 2.3, eq. 5), and the series of the
// datum conversion internal (reference) datum -> camera that the external fit models.
// Method, equations and measured figures: docs/design/external-fit.md (EXT-xxx).
//
// Per window of lines the unknown is one rotation delta = R_orbit_from_cam, constant over the
// window: the camera attitude at time t is q_gcrs_from_cam(t) = q_orbit(t) * delta with q_orbit the
// nadir frame of the GPS state (geometry/geometry nadirAttitude). For control point i (measured line l_i,
// sample s_i, ground point X_i) at t_i = t0 + l_i / line_rate:
//   observed   d_i = (tan psi_x(s_i), tan psi_y(s_i), 1) / |.|                 camera frame
//   predicted  v_i = delta^T R_orbit(t_i)^T R_gcrs_from_itrf(t_i) (X_i - C(t_i)) / |.|
// with C the perspective centre (GPS antenna minus the lever arm). Start: the closed-form Wahba
// solution (SVD); then Gauss-Newton on delta <- delta Exp(eps) over the direction-angle residuals
// (atan2(v_x, v_z) - psi_x(s_i), atan2(v_y, v_z) - psi_y(s_i)); iterative k-sigma rejection.
#pragma once

#include <string>
#include <vector>

#include "common/eigen.hpp"
#include "geometry/camera.hpp"
#include "io/control_points.hpp"
#include "io/orbit_file.hpp"
#include "io/plan_file.hpp"

namespace lfe::sim {

struct InversionOptions {
  double window_s = 0.0;        // sub-window length [s]; 0: the whole pass is one window
  double reject_k = 4.0;        // reject |residual component| > k * sigma (robust, 1.4826 MAD)
  double sigma_floor_px = 0.05; // sigma used for the rejection is at least this
  int max_rounds = 10;          // rejection rounds
};

struct WindowAttitude {
  std::string site, pass_id;
  double t_gps_s = 0.0;             // time the attitude is given at: the window's centre
  double line_begin = 0.0, line_end = 0.0;
  int used = 0, rejected = 0;
  std::vector<int> rejected_ids;
  int truth_outliers_rejected = 0, truth_outliers_kept = 0;  // against the file's truth-only flag
  double rms_px = 0.0;              // residual RMS per coordinate of the used points [px]
  double rms_arcsec = 0.0;          // the same in angle [arcsec]
  Quat q_gcrs_from_cam = Quat::Identity();
  Mat3 cov_rad2 = Mat3::Zero();     // error e of q_est = q_true Exp(e), camera frame x, y, z [rad^2]
  bool ok = false;
  std::string why;                  // when !ok
};

// The ground's camera pose sources, from its own files (no simulator): position and velocity from
// the orbit file, and as the body attitude either the orbit's nadir frame (orbitPose: the position
// source of boardPose and smoothedPose) or that frame rolled about body x by the plan's held roll
// (plannedPose: the attitude that turns the GPS lever arm during the pass; it refuses instants
// outside the hold, std::out_of_range). q_body_from_cam is the identity: the inversion solves for
// the camera attitude itself. The orbit must outlive the functions.
PoseFunction orbitPose(const Orbit& orbit);
PoseFunction plannedPose(const Orbit& orbit, const PlannedManoeuvre& m);

// The attitude per window. cam gives the camera model, the perspective centre and the GPS state
// (its pose function; its epoch must be f.t0_gps_s).
std::vector<WindowAttitude> invertAttitude(const ControlPointFile& f, const PushbroomCamera& cam,
                                           const InversionOptions& o);

// The reference-datum attitude q_gcrs_from_ref over time, from either source:
//   replay CSV of lfe-sim replay (columns t_gps_s,qw,qx,qy,qz: the board's q_j2000_from_cam, which
//   is its reference-datum attitude when the table has no Ext set), or
//   truth/day-NN.csv (q_ref = q_cam * D(Ext), D = math::datumRotation of the Ext angles).
struct ReferenceAttitude {
  std::vector<double> t;
  std::vector<Quat> q;
  // Slerp between the bracketing rows (at most max_gap_s apart); false outside or across a gap.
  bool at(double t_gps_s, Quat& q_out, double max_gap_s = 2.0) const;
};
ReferenceAttitude loadReferenceFromReplay(const std::vector<std::string>& paths);
ReferenceAttitude loadReferenceFromTruth(const std::vector<std::string>& paths);

// One sample of the series internal -> camera: R_cam_from_ref as yaw/roll/pitch (fsw
// math::datumAngles; the table's Ext convention), first-order sigmas from the window's covariance.
struct DatumSample {
  double t_gps_s, u_rad;
  double angles_arcsec[3];  // yaw, roll, pitch
  double sigma_arcsec[3];
  int used;
  double rms_px, rms_arcsec;
};
DatumSample datumSample(const WindowAttitude& w, const Quat& q_gcrs_from_ref, double u_rad);
void writeDatumSeries(const std::string& path, const std::vector<DatumSample>& series);

}  // namespace lfe::sim

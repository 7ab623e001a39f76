// A straightforward reference of the compensator's three-head cycle (the baseline of make
// target-perf, docs/design/performance.md): the same inputs and the same table, computed the
// textbook way with no hand optimisation. Eigen quaternions and matrices, Eigen's slerp between
// the bracketing samples, the pair frame from the bisector and difference of the two boresights
// (docs/design/attitude.md) as a 3x3 rotation turned into a quaternion by Eigen, the Fourier model
// as the textbook sum per axis with std::cos / std::sin of every harmonic (libm: per harmonic, axis
// and set; with shared_harmonics the harmonics are computed once per cycle for all sets instead), the datum corrections as Eigen AngleAxis
// rotations R = Rz(yaw) Rx(roll) Ry(pitch) applied as q_target = q_source * conj(R), the pair
// attitudes averaged (sign-aligned mean, normalised), the GPS phase with std::atan2. It does the
// checks the compensator's cycle does on its outputs, the textbook way: the inter-boresight
// monitor (each pair's angle by std::atan2 minus the nominal one, against the alarm limit) and the
// external model's coverage (std::fmod of the phase).
// Host/bench code: heap-free, but libm is used freely. Three-head mode only (the nominal scenario).
#pragma once

#include <Eigen/Geometry>

#include "compensator/compensator.hpp"
#include "table/table.hpp"

namespace lfe::bench {

class ReferenceCycle {
 public:
  void configure(const CompensatorConfig& config, bool shared_harmonics = false);
  void setTable(const CoefficientTable& table) { table_ = table; }

  void ingestStar(const StarSample& s);
  void ingestGps(const GpsFix& fix);
  struct Output {
    Eigen::Quaterniond q_j2000_from_cam;  // w >= 0
    double iba_deviation_rad[kPairCount];  // inter-boresight angle minus nominal, per pair
    bool iba_alarm;                        // some |deviation| above the configured limit
    bool ext_out_of_coverage;              // the phase outside the external model's coverage
  };
  // The cycle at epoch t_s. False when a head cannot be interpolated or the table has no phase
  // (the reference has no degraded modes).
  bool step(double t_s, Output& out);

 private:
  static constexpr int kHistory = 8;
  struct Sample {
    double t_s;
    Eigen::Quaterniond q;
  };
  Eigen::Matrix3d pairBasis(const Eigen::Vector3d& b1, const Eigen::Vector3d& b2) const;
  Eigen::Vector3d datumAngles(int set, double u_rad, const double* cos_nu, const double* sin_nu) const;  // [rad]

  Eigen::Vector3d body_boresight_[kHeadCount];
  double nominal_iba_rad_[kPairCount] = {0.0, 0.0, 0.0};
  double iba_alarm_rad_ = 0.0;
  CoefficientTable table_{};
  Sample history_[kHeadCount][kHistory];
  int count_[kHeadCount] = {0, 0, 0};
  bool shared_harmonics_ = false;
  bool have_gps_ = false;
  double gps_t_s_ = 0.0, gps_u_rad_ = 0.0, gps_rate_rad_s_ = 0.0;
};

}  // namespace lfe::bench

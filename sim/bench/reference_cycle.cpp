// The straightforward reference cycle (reference_cycle.hpp): textbook code, no hand optimisation.
#include "reference_cycle.hpp"

#include <cmath>

namespace lfe::bench {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kArcsecToRad = kPi / 648000.0;
constexpr double kEarthRateRadS = 7.2921151467e-5;  // WGS84
constexpr int kFirst[kPairCount] = {0, 0, 1};       // AB, AC, BC
constexpr int kSecond[kPairCount] = {1, 2, 2};

Eigen::Quaterniond toEigen(const WireQuat& q) { return Eigen::Quaterniond(q.w, q.x, q.y, q.z); }

// The angle between two unit vectors [rad], by atan2 (accurate at any angle).
double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// R = Rz(yaw) Rx(roll) Ry(pitch) (docs/icd/README.md).
Eigen::Quaterniond datumRotation(const Eigen::Vector3d& ypr_rad) {
  return Eigen::AngleAxisd(ypr_rad[0], Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(ypr_rad[1], Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(ypr_rad[2], Eigen::Vector3d::UnitY());
}

}  // namespace

void ReferenceCycle::configure(const CompensatorConfig& config, bool shared_harmonics) {
  shared_harmonics_ = shared_harmonics;
  for (int h = 0; h < kHeadCount; ++h) {
    body_boresight_[h] = toEigen(config.q_body_from_sensor[h]).normalized() * Eigen::Vector3d::UnitZ();
    count_[h] = 0;
  }
  for (int p = 0; p < kPairCount; ++p) {
    nominal_iba_rad_[p] = angleBetween(body_boresight_[kFirst[p]], body_boresight_[kSecond[p]]);
  }
  iba_alarm_rad_ = config.iba_alarm_rad;
  have_gps_ = false;
}

void ReferenceCycle::ingestStar(const StarSample& s) {
  const int h = static_cast<int>(s.head);
  if (h < 0 || h >= kHeadCount) return;
  Sample* hist = history_[h];
  if (count_[h] == kHistory) {  // drop the oldest
    for (int i = 1; i < kHistory; ++i) hist[i - 1] = hist[i];
    --count_[h];
  }
  hist[count_[h]].t_s = s.t_s;
  hist[count_[h]].q = toEigen(s.q_j2000_from_sensor).normalized();
  ++count_[h];
}

// Argument of latitude from the ECEF state: v + omega_E x r is the inertial velocity in the frame
// momentarily aligned with ECEF; u measured from the ascending node, rate |h| / |r|^2.
void ReferenceCycle::ingestGps(const GpsFix& fix) {
  const Eigen::Vector3d r(fix.r_ecef_m[0], fix.r_ecef_m[1], fix.r_ecef_m[2]);
  const Eigen::Vector3d v(fix.v_ecef_m_s[0], fix.v_ecef_m_s[1], fix.v_ecef_m_s[2]);
  const Eigen::Vector3d vi = v + Eigen::Vector3d(0.0, 0.0, kEarthRateRadS).cross(r);
  const Eigen::Vector3d hv = r.cross(vi);
  const Eigen::Vector3d node = Eigen::Vector3d::UnitZ().cross(hv);
  gps_u_rad_ = std::atan2(hv.norm() * r.z(), r.dot(node));
  gps_rate_rad_s_ = hv.norm() / r.squaredNorm();
  gps_t_s_ = fix.t_s;
  have_gps_ = true;
}

// The orthonormal pair basis [u v w] of two boresights: bisector, difference, their cross product.
Eigen::Matrix3d ReferenceCycle::pairBasis(const Eigen::Vector3d& b1, const Eigen::Vector3d& b2) const {
  Eigen::Matrix3d m;
  const Eigen::Vector3d u = (b1 + b2).normalized();
  const Eigen::Vector3d v = (b1 - b2).normalized();
  m.col(0) = u;
  m.col(1) = v;
  m.col(2) = u.cross(v);
  return m;
}

// The three angles of one datum set: a0 + sum_n a_n cos(n u) + b_n sin(n u) per axis, arcsec -> rad.
Eigen::Vector3d ReferenceCycle::datumAngles(int set, double u_rad, const double* cos_nu,
                                            const double* sin_nu) const {
  Eigen::Vector3d ypr;
  for (int axis = 0; axis < kAxisCount; ++axis) {
    const AxisCoefficients& c = table_.sets[set].axis[axis];
    double v = static_cast<double>(c.a0_arcsec);
    for (int n = 0; n < table_.harmonics; ++n) {
      const double cn = shared_harmonics_ ? cos_nu[n] : std::cos((n + 1) * u_rad);
      const double sn = shared_harmonics_ ? sin_nu[n] : std::sin((n + 1) * u_rad);
      v += static_cast<double>(c.a_arcsec[n]) * cn + static_cast<double>(c.b_arcsec[n]) * sn;
    }
    ypr[axis] = v * kArcsecToRad;
  }
  return ypr;
}

bool ReferenceCycle::step(double t_s, Output& out) {
  // 1. Every head interpolated at the epoch (slerp between the bracketing samples).
  Eigen::Vector3d bore[kHeadCount];
  for (int h = 0; h < kHeadCount; ++h) {
    const Sample* hist = history_[h];
    int k = -1;
    for (int i = 0; i + 1 < count_[h]; ++i) {
      if (hist[i].t_s <= t_s && t_s <= hist[i + 1].t_s) k = i;
    }
    if (k < 0) return false;
    const double a = (t_s - hist[k].t_s) / (hist[k + 1].t_s - hist[k].t_s);
    const Eigen::Quaterniond q = hist[k].q.slerp(a, hist[k + 1].q);
    bore[h] = q * Eigen::Vector3d::UnitZ();
  }
  if (!have_gps_) return false;

  // The inter-boresight monitor.
  out.iba_alarm = false;
  for (int p = 0; p < kPairCount; ++p) {
    out.iba_deviation_rad[p] = angleBetween(bore[kFirst[p]], bore[kSecond[p]]) - nominal_iba_rad_[p];
    if (std::fabs(out.iba_deviation_rad[p]) > iba_alarm_rad_) out.iba_alarm = true;
  }

  // 2. Phase (and, shared, the harmonics: libm for every one).
  const double u = gps_u_rad_ + gps_rate_rad_s_ * (t_s - gps_t_s_);
  double cos_nu[kMaxHarmonics], sin_nu[kMaxHarmonics];
  for (int n = 0; shared_harmonics_ && n < table_.harmonics; ++n) {
    cos_nu[n] = std::cos((n + 1) * u);
    sin_nu[n] = std::sin((n + 1) * u);
  }

  // 3. Pair attitudes, each corrected onto the reference datum, averaged.
  const int ref = static_cast<int>(table_.reference);
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  Eigen::Vector4d first = Eigen::Vector4d::Zero();
  for (int p = 0; p < kPairCount; ++p) {
    const Eigen::Matrix3d measured = pairBasis(bore[kFirst[p]], bore[kSecond[p]]);
    const Eigen::Matrix3d body = pairBasis(body_boresight_[kFirst[p]], body_boresight_[kSecond[p]]);
    Eigen::Quaterniond q(Eigen::Matrix3d(measured * body.transpose()));
    if (p != ref && (table_.set_mask & (1u << p)) != 0u) {
      q = q * datumRotation(datumAngles(p, u, cos_nu, sin_nu)).conjugate();
    }
    Eigen::Vector4d c = q.coeffs();
    if (p == 0) {
      first = c;
    } else if (c.dot(first) < 0.0) {
      c = -c;
    }
    sum += c;
  }
  Eigen::Quaterniond q_ref(sum[3], sum[0], sum[1], sum[2]);
  q_ref.normalize();

  // 4. The three-head residual, then reference -> camera.
  const int abc = static_cast<int>(SetId::ABC), ext = static_cast<int>(SetId::Ext);
  if ((table_.set_mask & (1u << abc)) != 0u) {
    q_ref = q_ref * datumRotation(datumAngles(abc, u, cos_nu, sin_nu)).conjugate();
  }
  Eigen::Quaterniond q_cam = q_ref;
  out.ext_out_of_coverage = false;
  if ((table_.set_mask & (1u << ext)) != 0u) {
    q_cam = q_ref * datumRotation(datumAngles(ext, u, cos_nu, sin_nu)).conjugate();
    double since_start = std::fmod(u - static_cast<double>(table_.ext_cover_start_rad), 2.0 * kPi);
    if (since_start < 0.0) since_start += 2.0 * kPi;
    out.ext_out_of_coverage = !(since_start < static_cast<double>(table_.ext_cover_length_rad));
  }
  q_cam.normalize();
  if (q_cam.w() < 0.0) q_cam.coeffs() = -q_cam.coeffs();
  out.q_j2000_from_cam = q_cam;
  return true;
}

}  // namespace lfe::bench

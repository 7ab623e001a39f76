#include "geometry/camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace lfe::sim {
namespace {

constexpr int kMaxSampleIterations = 50;
constexpr double kSampleTolerancePx = 1e-9;
constexpr int kMaxTimeIterations = 60;
constexpr double kLineTolerance = 1e-6;   // 0.5 um on the ground at 0.5 m per line
constexpr double kResidualToleranceRad = 1e-12;
constexpr double kFirstTimeStepS = 1e-3;  // second point of the secant
constexpr int kMaxHalvings = 40;          // damping: a step that makes |g| grow is halved
constexpr int kMaxHeightIterations = 50;
constexpr double kHeightToleranceM = 1e-7;

double cubic(const std::array<double, 4>& c, double s) { return c[0] + s * (c[1] + s * (c[2] + s * c[3])); }
double cubicSlope(const std::array<double, 4>& c, double s) { return c[1] + s * (2.0 * c[2] + s * 3.0 * c[3]); }

// Smallest and largest of the cubic c over [lo, hi]: at the ends or where its slope vanishes.
void cubicRange(const std::array<double, 4>& c, double lo, double hi, double& mn, double& mx) {
  mn = std::min(cubic(c, lo), cubic(c, hi));
  mx = std::max(cubic(c, lo), cubic(c, hi));
  const double qa = 3.0 * c[3], qb = 2.0 * c[2], qc = c[1];  // slope qa s^2 + qb s + qc
  double roots[2];
  int n = 0;
  if (qa == 0.0) {
    if (qb != 0.0) roots[n++] = -qc / qb;
  } else if (qb * qb - 4.0 * qa * qc >= 0.0) {
    const double sq = std::sqrt(qb * qb - 4.0 * qa * qc);
    roots[n++] = (-qb - sq) / (2.0 * qa);
    roots[n++] = (-qb + sq) / (2.0 * qa);
  }
  for (int k = 0; k < n; ++k) {
    if (roots[k] > lo && roots[k] < hi) {
      mn = std::min(mn, cubic(c, roots[k]));
      mx = std::max(mx, cubic(c, roots[k]));
    }
  }
}

// Smallest slope of c over [lo, hi]: the slope is a quadratic, least at an end or at its vertex.
double minSlope(const std::array<double, 4>& c, double lo, double hi) {
  double m = std::min(cubicSlope(c, lo), cubicSlope(c, hi));
  if (c[3] > 0.0) {
    const double v = -c[2] / (3.0 * c[3]);
    if (v > lo && v < hi) m = std::min(m, cubicSlope(c, v));
  }
  return m;
}

}  // namespace

std::string checkCameraModel(const CameraModel& m) {
  if (!(m.detectors >= 1 && m.detectors <= 200000)) return "detectors: out of range [1, 200000]";
  if (!(m.line_rate_hz >= 1.0 && m.line_rate_hz <= 1e6)) return "line_rate_hz: out of range [1, 1e6]";
  const double hi = m.detectors - 1.0;
  const std::pair<const char*, const std::array<double, 4>*> polys[] = {{"psi_x_rad", &m.psi_x_rad},
                                                                          {"psi_y_rad", &m.psi_y_rad}};
  for (const auto& p : polys) {
    for (double c : *p.second) {
      if (!std::isfinite(c)) return std::string(p.first) + ": coefficients must be finite";
    }
    double mn = 0.0, mx = 0.0;
    cubicRange(*p.second, 0.0, hi, mn, mx);
    if (!(mn >= -0.5 && mx <= 0.5)) return std::string(p.first) + ": |psi| must stay within 0.5 rad over the line";
  }
  if (!(minSlope(m.psi_y_rad, 0.0, hi) > 0.0)) {
    return "psi_y_rad: must increase strictly along the line (d psi_y / ds > 0)";
  }
  for (int a = 0; a < 3; ++a) {
    if (!(std::fabs(m.gps_lever_arm_body_m[a]) <= 20.0)) return "gps_lever_arm_body_m: out of range [-20, 20] m";
  }
  return "";
}

const char* cameraStatusName(CameraStatus s) {
  switch (s) {
    case CameraStatus::Ok: return "ok";
    case CameraStatus::BehindCamera: return "behind camera";
    case CameraStatus::BelowHorizon: return "below horizon";
    case CameraStatus::NotConverged: return "not converged";
    case CameraStatus::NoIntersection: return "no intersection";
  }
  return "?";
}

bool intersectRaisedEllipsoid(const Vec3& p, const Vec3& u, double h_m, Vec3& hit, double& range_m) {
  // In coordinates scaled by the semi-axes the ellipsoid is the unit sphere:
  // |q + lambda w|^2 = 1, i.e. (w.w) lambda^2 + 2 (q.w) lambda + (q.q - 1) = 0.
  const double A = kWgs84A_m + h_m, B = kWgs84B_m + h_m;
  const Vec3 q(p.x() / A, p.y() / A, p.z() / B);
  const Vec3 w(u.x() / A, u.y() / A, u.z() / B);
  const double aa = w.dot(w), bb = q.dot(w), cc = q.dot(q) - 1.0;
  const double disc = bb * bb - aa * cc;
  if (!(cc > 0.0) || !(bb < 0.0) || !(disc >= 0.0)) return false;  // inside, looking away, or missing
  // The nearer root (-bb - sqrt(disc)) / aa, written without cancellation.
  const double lambda = cc / (std::sqrt(disc) - bb);
  hit = p + lambda * u;
  range_m = lambda * u.norm();
  return true;
}

PushbroomCamera::PushbroomCamera(const CameraModel& model, PoseFunction pose, const EarthFrames& frames,
                                 double t0_gps_s)
    : model_(model), pose_(std::move(pose)), frames_(frames), t0_(t0_gps_s) {
  const std::string why = checkCameraModel(model_);
  if (!why.empty()) throw std::invalid_argument("camera model: " + why);
  if (!pose_) throw std::invalid_argument("camera: no pose function");
}

double PushbroomCamera::psiX(double s) const { return cubic(model_.psi_x_rad, s); }
double PushbroomCamera::psiY(double s) const { return cubic(model_.psi_y_rad, s); }
double PushbroomCamera::dPsiY(double s) const { return cubicSlope(model_.psi_y_rad, s); }

Vec3 PushbroomCamera::lookDirection(double s) const {
  return Vec3(std::tan(psiX(s)), std::tan(psiY(s)), 1.0).normalized();
}

CameraStatus PushbroomCamera::sampleOf(double psi_y_rad, double& s) const {
  s = (psi_y_rad - model_.psi_y_rad[0]) / model_.psi_y_rad[1];  // the linear part's answer
  for (int k = 0; k < kMaxSampleIterations; ++k) {
    const double slope = dPsiY(s);
    if (!(slope > 0.0)) return CameraStatus::NotConverged;  // beyond the monotonic range
    const double ds = (psiY(s) - psi_y_rad) / slope;
    s -= ds;
    if (std::fabs(ds) < kSampleTolerancePx) return CameraStatus::Ok;
  }
  return CameraStatus::NotConverged;
}

LineGeometry PushbroomCamera::lineGeometry(double line) const { return geometryAt(line / model_.line_rate_hz); }

LineGeometry PushbroomCamera::geometryAt(double dt_s) const {
  LineGeometry g;
  g.dt_s = dt_s;
  g.pose = pose_(t0_, dt_s);
  g.R_itrf_from_gcrs = frames_.itrfFromGcrs(t0_, dt_s);
  const Quat q_gcrs_from_body = g.pose.q_gcrs_from_body.normalized();
  // Seed eq. 4: the ground vector in the body frame is R_body_from_gcrs (X - X_gps) - B with
  // B = perspective centre - antenna = -lever arm.
  g.centre_gcrs_m = g.pose.r_antenna_gcrs_m - q_gcrs_from_body.toRotationMatrix() * model_.gps_lever_arm_body_m;
  g.centre_itrf_m = g.R_itrf_from_gcrs * g.centre_gcrs_m;
  g.R_gcrs_from_cam = (q_gcrs_from_body * g.pose.q_body_from_cam.normalized()).toRotationMatrix();
  g.R_itrf_from_cam = g.R_itrf_from_gcrs * g.R_gcrs_from_cam;
  return g;
}

bool PushbroomCamera::residual(const Vec3& X, double dt_s, double& g, double& s, Vec3& centre,
                               double& z_cam) const {
  const LineGeometry geo = geometryAt(dt_s);
  centre = geo.centre_itrf_m;
  const Vec3 p = geo.R_itrf_from_cam.transpose() * (X - geo.centre_itrf_m);
  z_cam = p.z();
  // On the look direction of s: y / z = tan psi_y(s) and x / z = tan psi_x(s) (Wang et al. eq. 4).
  if (sampleOf(std::atan2(p.y(), p.z()), s) != CameraStatus::Ok) return false;
  g = std::atan2(p.x(), p.z()) - psiX(s);
  return true;
}

CameraStatus PushbroomCamera::project(const Vec3& X, ImagePoint& out, double line_guess) const {
  double dt0 = line_guess / model_.line_rate_hz, dt1 = dt0 + kFirstTimeStepS;
  double g0 = 0.0, g1 = 0.0, s = 0.0, z = 0.0;
  Vec3 centre;
  if (!residual(X, dt0, g0, s, centre, z) || !residual(X, dt1, g1, s, centre, z)) return CameraStatus::NotConverged;
  for (int it = 1; it <= kMaxTimeIterations; ++it) {
    if (g1 == g0) return CameraStatus::NotConverged;
    double dt2 = dt1 - g1 * (dt1 - dt0) / (g1 - g0);
    double g2 = 0.0;
    // g is an angle (atan-shaped in time far from the line): halve a step that does not reduce |g|,
    // unless |g| is already at the tolerance (there it is rounding noise).
    int halvings = 0;
    while (!residual(X, dt2, g2, s, centre, z) ||
           (std::fabs(g2) > std::fabs(g1) && std::fabs(g2) >= kResidualToleranceRad)) {
      if (++halvings > kMaxHalvings) return CameraStatus::NotConverged;
      dt2 = 0.5 * (dt1 + dt2);
    }
    dt0 = dt1, g0 = g1;
    dt1 = dt2, g1 = g2;
    // Converged: the last step below the tolerance, and not because damping shrank it far from
    // the solution (|g| < 1e-12 rad is 0.5 um at 490 km).
    if (std::fabs(dt1 - dt0) * model_.line_rate_hz < kLineTolerance && std::fabs(g1) < kResidualToleranceRad) {
      out.line = dt1 * model_.line_rate_hz;
      out.sample = s;
      out.iterations = it;
      if (!(z > 0.0)) return CameraStatus::BehindCamera;
      // The ellipsoid's outward normal at X is along (x / a^2, y / a^2, z / b^2).
      const Vec3 normal(X.x() / (kWgs84A_m * kWgs84A_m), X.y() / (kWgs84A_m * kWgs84A_m), X.z() / (kWgs84B_m * kWgs84B_m));
      return (centre - X).dot(normal) > 0.0 ? CameraStatus::Ok : CameraStatus::BelowHorizon;
    }
  }
  return CameraStatus::NotConverged;
}

CameraStatus PushbroomCamera::locate(double line, double sample, double height_m, GroundPoint& out) const {
  return locate(line, sample, [height_m](double, double) { return height_m; }, out);
}

CameraStatus PushbroomCamera::locate(double line, double sample, const HeightFunction& height,
                                     GroundPoint& out) const {
  const LineGeometry geo = lineGeometry(line);
  const Vec3 u = geo.R_itrf_from_cam * lookDirection(sample);
  // The ellipsoid raised by h_e is not the surface of geodetic height h_e (it is at the equator
  // and the poles): correct h_e by the height found until it matches the terrain's (fixed point;
  // contracts while |terrain slope * tan(incidence)| < 1).
  double h_e = 0.0;
  for (int k = 1; k <= kMaxHeightIterations; ++k) {
    if (!intersectRaisedEllipsoid(geo.centre_itrf_m, u, h_e, out.itrf_m, out.range_m)) {
      return CameraStatus::NoIntersection;
    }
    itrfToGeodetic(out.itrf_m, out.lat_rad, out.lon_rad, out.h_m);
    const double dh = height(out.lat_rad, out.lon_rad) - out.h_m;
    out.iterations = k;
    if (std::fabs(dh) < kHeightToleranceM) return CameraStatus::Ok;
    h_e += dh;
  }
  return CameraStatus::NotConverged;
}

}  // namespace lfe::sim

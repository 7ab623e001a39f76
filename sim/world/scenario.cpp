#include "world/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "geometry/geometry.hpp"
#include "math/rotation.hpp"

namespace lfe::sim {
namespace {

constexpr double kMu = 3.986004418e14;      // [m^3/s^2] WGS84 GM
constexpr double kEarthRadius = 6378137.0;  // [m] WGS84 a
constexpr double kJ2 = 1.08262668e-3;       // EGM96 / WGS84 C20 (normalised -C20 * sqrt 5)
constexpr double kTropicalYear = 365.2421897 * 86400.0;
constexpr double kTwoPi = 2.0 * kPiHost;

double wrap(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

}  // namespace

double AxisSeries::at(double u) const {
  if (c.empty()) return 0.0;
  double v = c[0];
  const int m = static_cast<int>((c.size() - 1) / 2);
  for (int n = 1; n <= m; ++n) v += c[2 * n - 1] * std::cos(n * u) + c[2 * n] * std::sin(n * u);
  return v;
}

// ---------------------------------------------------------------------------------------------
// Scenario file
// ---------------------------------------------------------------------------------------------
namespace {

using nlohmann::json;

struct Ctx {
  const std::string& path;
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::runtime_error("scenario '" + path + "': " + field + ": " + what);
  }
};

double num(const Ctx& c, const json& j, const char* key, const std::string& where, double dflt,
           double lo, double hi) {
  if (!j.contains(key)) return dflt;
  const json& v = j.at(key);
  if (!v.is_number()) c.fail(where + key, "must be a number");
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi)) {
    c.fail(where + key, "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return x;
}

AxisSeries series(const Ctx& c, const json& j, const std::string& where) {
  if (!j.is_array() || j.empty() || j.size() % 2 == 0 ||
      (j.size() - 1) / 2 > static_cast<size_t>(kScenarioMaxHarmonics)) {
    c.fail(where, "must be [c0, a1, b1, ..., aM, bM] with M <= 8 (arcsec)");
  }
  AxisSeries s;
  for (const auto& x : j) {
    if (!x.is_number() || !std::isfinite(x.get<double>()) || std::fabs(x.get<double>()) > 3600.0) {
      c.fail(where, "coefficients must be finite numbers within +/-3600 arcsec");
    }
    s.c.push_back(x.get<double>());
  }
  return s;
}

// A fixed-length array of n numbers into out (key absent: out unchanged).
void numbers(const Ctx& c, const json& j, const char* key, const std::string& where, double* out, size_t n) {
  if (!j.contains(key)) return;
  const json& v = j.at(key);
  if (!v.is_array() || v.size() != n) c.fail(where + key, "must be an array of " + std::to_string(n) + " numbers");
  for (size_t k = 0; k < n; ++k) {
    if (!v[k].is_number() || !std::isfinite(v[k].get<double>())) c.fail(where + key, "must hold finite numbers");
    out[k] = v[k].get<double>();
  }
}

void cameraModel(const Ctx& c, const json& j, CameraModel& m) {
  const std::string w = "camera.model.";
  if (j.contains("detectors")) {
    if (!j["detectors"].is_number_integer()) c.fail(w + "detectors", "must be an integer");
    m.detectors = static_cast<int>(std::clamp<int64_t>(j["detectors"].get<int64_t>(), -1, 1 << 30));
  }
  m.line_rate_hz = num(c, j, "line_rate_hz", w, m.line_rate_hz, 1.0, 1e6);
  numbers(c, j, "psi_x_rad", w, m.psi_x_rad.data(), m.psi_x_rad.size());
  numbers(c, j, "psi_y_rad", w, m.psi_y_rad.data(), m.psi_y_rad.size());
  numbers(c, j, "gps_lever_arm_body_m", w, m.gps_lever_arm_body_m.data(), 3);
  const std::string why = checkCameraModel(m);
  if (!why.empty()) c.fail(w + why.substr(0, why.find(':')), why.substr(why.find(':') + 2));
}

}  // namespace

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open scenario '" + path + "'");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw std::runtime_error("scenario '" + path + "': not valid JSON: " + e.what());
  }
  const Ctx c{path};
  if (!j.is_object() || j.value("format", "") != "lfe-scenario-1") {
    c.fail("format", "must be \"lfe-scenario-1\"");
  }
  Scenario s;
  try {
    s.name = j.value("name", std::string("unnamed"));
    if (j.contains("seed")) {
      if (!j["seed"].is_number_unsigned()) c.fail("seed", "must be a non-negative integer");
      s.seed = j["seed"].get<uint64_t>();
    }
    s.t_start_gps_s = num(c, j, "start_gps_s", "", s.t_start_gps_s, 1.2e9, 2.0e9);
    s.days = num(c, j, "days", "", s.days, 1e-3, 60.0);
    const std::string ref = j.value("reference", std::string("BC"));
    if (ref == "AB") s.reference = Pair::AB;
    else if (ref == "AC") s.reference = Pair::AC;
    else if (ref == "BC") s.reference = Pair::BC;
    else c.fail("reference", "must be AB, AC or BC");

    const json o = j.value("orbit", json::object());
    s.altitude_m = num(c, o, "altitude_m", "orbit.", s.altitude_m, 200e3, 2000e3);
    if (o.contains("inclination_deg")) {
      if (o["inclination_deg"].is_string() && o["inclination_deg"] == "sun-synchronous") {
        s.sun_synchronous = true;
      } else {
        s.sun_synchronous = false;
        s.inclination_deg = num(c, o, "inclination_deg", "orbit.", 0.0, 0.0, 180.0);
      }
    }
    s.ltdn_hours = num(c, o, "ltdn_hours", "orbit.", s.ltdn_hours, 0.0, 24.0);
    s.u0_deg = num(c, o, "u0_deg", "orbit.", s.u0_deg, -360.0, 360.0);

    const json g = j.value("gps", json::object());
    s.gps_rate_hz = num(c, g, "rate_hz", "gps.", s.gps_rate_hz, 0.1, 10.0);
    s.gps_sigma_position_m = num(c, g, "sigma_position_m", "gps.", s.gps_sigma_position_m, 0.0, 1000.0);
    s.gps_sigma_velocity_m_s = num(c, g, "sigma_velocity_m_s", "gps.", s.gps_sigma_velocity_m_s, 0.0, 10.0);
    s.gps_latency_s = num(c, g, "latency_s", "gps.", s.gps_latency_s, 0.0, 0.5);

    const json h = j.value("heads", json::object());
    s.head_rate_hz = num(c, h, "rate_hz", "heads.", s.head_rate_hz, 1.0, 20.0);
    s.noise_cross_arcsec = num(c, h, "noise_cross_arcsec", "heads.", s.noise_cross_arcsec, 0.0, 100.0);
    s.noise_roll_arcsec = num(c, h, "noise_roll_arcsec", "heads.", s.noise_roll_arcsec, 0.0, 1000.0);
    s.sun_exclusion_deg = num(c, h, "sun_exclusion_deg", "heads.", s.sun_exclusion_deg, 0.0, 90.0);
    s.earth_limb_margin_deg = num(c, h, "earth_limb_margin_deg", "heads.", s.earth_limb_margin_deg, -90.0, 90.0);
    s.reacquisition_s = num(c, h, "reacquisition_s", "heads.", s.reacquisition_s, 0.0, 600.0);
    s.drift_per_deg_beta = num(c, h, "drift_per_deg_beta", "heads.", s.drift_per_deg_beta, -1.0, 1.0);
    s.nonperiodic_arcsec = num(c, h, "nonperiodic_arcsec", "heads.", s.nonperiodic_arcsec, 0.0, 100.0);
    const char* names[kHeadCount] = {"A", "B", "C"};
    for (int k = 0; k < kHeadCount; ++k) {
      const json hk = h.value(names[k], json::object());
      const std::string w = std::string("heads.") + names[k] + ".";
      s.head_offset_s[k] = num(c, hk, "time_offset_s", w, s.head_offset_s[k], 0.0, 1.0);
      s.head_latency_s[k] = num(c, hk, "latency_s", w, s.head_latency_s[k], 0.0, 0.5);
      if (hk.contains("installation")) {
        const json in_ = hk["installation"];
        const double tilt = num(c, in_, "tilt_deg", w + "installation.", 40.0, 0.0, 180.0);
        const double az = num(c, in_, "azimuth_deg", w + "installation.", 0.0, -360.0, 360.0);
        const double roll = num(c, in_, "roll_deg", w + "installation.", 0.0, -360.0, 360.0);
        s.mission.compensator.q_body_from_sensor[k] = installation(tilt, az, roll);
      }
      const json d = hk.value("deformation_arcsec", json::object());
      const char* axes[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        if (d.contains(axes[a])) s.head_deformation[k][a] = series(c, d[axes[a]], w + "deformation_arcsec." + axes[a]);
      }
    }

    const json cam = j.value("camera", json::object());
    const json cd = cam.value("deformation_arcsec", json::object());
    const char* cax[3] = {"yaw", "roll", "pitch"};
    for (int a = 0; a < 3; ++a) {
      if (cd.contains(cax[a])) s.camera_deformation[a] = series(c, cd[cax[a]], std::string("camera.deformation_arcsec.") + cax[a]);
    }
    if (cam.contains("model")) {
      if (!cam["model"].is_object()) c.fail("camera.model", "must be an object");
      cameraModel(c, cam["model"], s.camera_model);
    }

    const json sw = j.value("side_swing", json::object());
    s.swing_max_deg = num(c, sw, "max_deg", "side_swing.", s.swing_max_deg, 0.0, 60.0);
    s.swing_rate_deg_s = num(c, sw, "rate_deg_s", "side_swing.", s.swing_rate_deg_s, 0.01, 10.0);
    s.swing_accel_deg_s2 = num(c, sw, "accel_deg_s2", "side_swing.", s.swing_accel_deg_s2, 0.001, 10.0);
    s.swing_hold_s = num(c, sw, "hold_s", "side_swing.", s.swing_hold_s, 0.0, 600.0);
    s.swing_min_sun_elevation_deg = num(c, sw, "min_sun_elevation_deg", "side_swing.", s.swing_min_sun_elevation_deg, -90.0, 90.0);
    for (const auto& site : sw.value("sites", json::array())) {
      Site st;
      st.name = site.value("name", std::string("site"));
      st.lat_deg = num(c, site, "lat_deg", "side_swing.sites[" + st.name + "].", 0.0, -90.0, 90.0);
      st.lon_deg = num(c, site, "lon_deg", "side_swing.sites[" + st.name + "].", 0.0, -180.0, 360.0);
      st.height_m = num(c, site, "height_m", "side_swing.sites[" + st.name + "].", 0.0, -500.0, 9000.0);
      if (site.contains("days")) {
        const std::string field = "side_swing.sites[" + st.name + "].days";
        if (!site["days"].is_array()) c.fail(field, "must be an array of day numbers (1 = the first day)");
        for (const auto& d : site["days"]) {
          if (!d.is_number_integer() || d.get<int>() < 1 || d.get<int>() > 366) {
            c.fail(field, "day numbers must be integers 1 .. 366");
          }
          st.days.push_back(d.get<int>());
        }
      }
      s.sites.push_back(st);
    }

    const json gc = j.value("gcp", json::object());
    if (gc.contains("enabled")) {
      if (!gc["enabled"].is_boolean()) c.fail("gcp.enabled", "must be true or false");
      s.gcp.enabled = gc["enabled"].get<bool>();
    }
    if (gc.contains("points") && !gc["points"].is_number_integer()) c.fail("gcp.points", "must be an integer");
    s.gcp.points = static_cast<int>(num(c, gc, "points", "gcp.", s.gcp.points, 2, 10000));
    s.gcp.window_s = num(c, gc, "window_s", "gcp.", s.gcp.window_s, 0.01, 60.0);
    s.gcp.noise_px = num(c, gc, "noise_px", "gcp.", s.gcp.noise_px, 0.0, 100.0);
    s.gcp.outlier_rate = num(c, gc, "outlier_rate", "gcp.", s.gcp.outlier_rate, 0.0, 0.5);
    s.gcp.outlier_min_px = num(c, gc, "outlier_min_px", "gcp.", s.gcp.outlier_min_px, 0.0, 10000.0);
    s.gcp.outlier_max_px = num(c, gc, "outlier_max_px", "gcp.", s.gcp.outlier_max_px, s.gcp.outlier_min_px, 10000.0);
    s.gcp.terrain_amplitude_m = num(c, gc, "terrain_amplitude_m", "gcp.", s.gcp.terrain_amplitude_m, 0.0, 2000.0);
    if (s.gcp.enabled && s.gcp.window_s > s.swing_hold_s) c.fail("gcp.window_s", "must not exceed side_swing.hold_s");

    const json t = j.value("truth", json::object());
    s.truth_rate_hz = num(c, t, "rate_hz", "truth.", s.truth_rate_hz, 0.01, 20.0);

    const json m = j.value("mission", json::object());
    CompensatorConfig& cc = s.mission.compensator;
    cc.max_interpolation_gap_s = num(c, m, "max_interpolation_gap_s", "mission.", cc.max_interpolation_gap_s, 0.0, 10.0);
    cc.max_extrapolation_s = num(c, m, "max_extrapolation_s", "mission.", cc.max_extrapolation_s, 0.0, 10.0);
    cc.min_extrapolation_base_s = num(c, m, "min_extrapolation_base_s", "mission.", cc.min_extrapolation_base_s, 0.0, 10.0);
    s.mission.cycle_period_s = num(c, m, "cycle_period_s", "mission.", s.mission.cycle_period_s, 0.01, 10.0);
    s.mission.replay_lag_s = num(c, m, "replay_lag_s", "mission.", s.mission.replay_lag_s, 0.0, kMaxReplayLagS);
  } catch (const json::exception& e) {
    throw std::runtime_error("scenario '" + path + "': " + e.what());
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Manoeuvres
// ---------------------------------------------------------------------------------------------
namespace {

// Duration of a rest-to-rest slew through angle a with rate and acceleration limits.
double slewTime(double a, double rate, double accel) {
  if (a >= rate * rate / accel) return a / rate + rate / accel;
  return 2.0 * std::sqrt(a / accel);
}

// Angle reached after tau seconds of that slew.
double slewAngle(double tau, double a, double rate, double accel) {
  const double T = slewTime(a, rate, accel);
  if (tau <= 0.0) return 0.0;
  if (tau >= T) return a;
  const double ta = a >= rate * rate / accel ? rate / accel : T / 2.0;
  if (tau < ta) return 0.5 * accel * tau * tau;
  if (tau > T - ta) return a - 0.5 * accel * (T - tau) * (T - tau);
  return 0.5 * accel * ta * ta + rate * (tau - ta);
}

}  // namespace

double Manoeuvre::rollAt(double t, double rate, double accel, double hold_s, double dt_s) const {
  const double a = std::fabs(roll_rad);
  const double sign = roll_rad < 0.0 ? -1.0 : 1.0;
  const double T = slewTime(a, rate, accel);
  const double hold_begin = t_centre_gps_s - 0.5 * hold_s;
  const double hold_end = t_centre_gps_s + 0.5 * hold_s;
  if ((t - hold_begin) + dt_s < 0.0) return sign * slewAngle((t - (hold_begin - T)) + dt_s, a, rate, accel);
  if ((t - hold_end) + dt_s <= 0.0) return roll_rad;
  return sign * (a - slewAngle((t - hold_end) + dt_s, a, rate, accel));
}

// ---------------------------------------------------------------------------------------------
// Model
// ---------------------------------------------------------------------------------------------
ScenarioModel::ScenarioModel(const Scenario& s)
    : s_(s),
      truth_(s.mission, s.reference),
      t_end_(s.t_start_gps_s + s.days * 86400.0),
      frames_(s.t_start_gps_s - 3600.0, s.t_start_gps_s + s.days * 86400.0 + 3600.0) {
  a_m_ = kEarthRadius + s.altitude_m;
  const double n = std::sqrt(kMu / (a_m_ * a_m_ * a_m_));
  const double k = 1.5 * kJ2 * (kEarthRadius / a_m_) * (kEarthRadius / a_m_) * n;
  if (s.sun_synchronous) {
    const double ci = -(kTwoPi / kTropicalYear) / k;
    if (!(ci >= -1.0 && ci <= 1.0)) throw std::runtime_error("no sun-synchronous inclination at this altitude");
    incl_ = std::acos(ci);
  } else {
    incl_ = s.inclination_deg * kDegHost;
  }
  const double ci = std::cos(incl_);
  raan_rate_ = -k * ci;
  u_rate_ = n + 0.5 * k * (8.0 * ci * ci - 2.0);  // n + (3/4) n J2 (R/a)^2 (8 cos^2 i - 2)
  const Vec3 sun0 = frames_.sunDirection(s.t_start_gps_s);
  raan0_ = wrap(std::atan2(sun0.y(), sun0.x()) + s.ltdn_hours * 15.0 * kDegHost);
  beta0_deg_ = betaDeg(s.t_start_gps_s);

  std::mt19937_64 rng(s.seed ^ 0x9e3779b97f4a7c15ull);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double orbit = kTwoPi / u_rate_;
  for (int h = 0; h < kHeadCount; ++h) {
    for (int a = 0; a < 3; ++a) {
      for (int t = 0; t < 4; ++t) {
        // Periods between 0.3 and 20 orbits, log-uniform, with a frequency at least 0.1 cycles
        // per orbit away from every orbit harmonic, so that no Fourier series in u represents them.
        double p = 0.0;
        for (;;) {
          p = orbit * std::exp(std::log(0.3) + uni(rng) * (std::log(20.0) - std::log(0.3)));
          const double f = orbit / p;  // cycles per orbit
          if (std::round(f) < 1.0 || std::fabs(f - std::round(f)) >= 0.1) break;
        }
        np_period_[h][a][t] = p;
        np_phase_[h][a][t] = kTwoPi * uni(rng);
      }
    }
  }
  planManoeuvres();
}

void ScenarioModel::meanState(double t, Vec3& r, Vec3& v, double dt_s) const {
  const double dt = (t - s_.t_start_gps_s) + dt_s;
  const double u = s_.u0_deg * kDegHost + u_rate_ * dt;
  const double raan = raan0_ + raan_rate_ * dt;
  const double cu = std::cos(u), su = std::sin(u), ci = std::cos(incl_), si = std::sin(incl_);
  const double co = std::cos(raan), so = std::sin(raan);
  r = a_m_ * Vec3(co * cu - so * su * ci, so * cu + co * su * ci, su * si);
  const Vec3 dr_du(-co * su - so * cu * ci, -so * su + co * cu * ci, cu * si);
  const Vec3 dr_draan(-so * cu - co * su * ci, co * cu - so * su * ci, 0.0);
  v = a_m_ * (u_rate_ * dr_du + raan_rate_ * dr_draan);
}

ScenarioModel::State ScenarioModel::stateAt(double t, double dt_s) const {
  State st;
  st.t_s = t + dt_s;
  meanState(t, st.r_gcrs_m, st.v_gcrs_m_s, dt_s);
  st.u_rad = frames_.argumentOfLatitude(st.t_s, st.r_gcrs_m, st.v_gcrs_m_s);
  st.roll_rad = rollAt(t, dt_s);
  const Quat q_nadir = nadirAttitude(st.r_gcrs_m, st.v_gcrs_m_s);
  st.q_gcrs_from_body = st.roll_rad == 0.0
                            ? q_nadir
                            : (q_nadir * Quat(Eigen::AngleAxisd(st.roll_rad, Vec3::UnitX()))).normalized();
  return st;
}

void ScenarioModel::itrf(const State& st, Vec3& r, Vec3& v) const {
  frames_.toItrf(st.t_s, st.r_gcrs_m, st.v_gcrs_m_s, r, v);
}

double ScenarioModel::betaDeg(double t) const {
  const double raan = raan0_ + raan_rate_ * (t - s_.t_start_gps_s);
  const Vec3 h(std::sin(raan) * std::sin(incl_), -std::cos(raan) * std::sin(incl_), std::cos(incl_));
  return std::asin(std::clamp(h.dot(frames_.sunDirection(t)), -1.0, 1.0)) / kDegHost;
}

bool ScenarioModel::inSunlight(const Vec3& r, double t) const {
  const Vec3 sun = frames_.sunDirection(t);
  const double along = r.dot(sun);
  return along > 0.0 || (r - along * sun).norm() > kEarthRadius;  // cylindrical shadow
}

TrueInstallation ScenarioModel::installationAt(const State& st) const { return deformed(st, false); }
TrueInstallation ScenarioModel::installationAtPhase(const State& st) const { return deformed(st, true); }

TrueInstallation ScenarioModel::deformed(const State& st, bool periodic_only) const {
  TrueInstallation inst;
  const double scale = periodic_only ? 1.0 : 1.0 + s_.drift_per_deg_beta * (betaDeg(st.t_s) - beta0_deg_);
  const double np_amp = periodic_only ? 0.0 : s_.nonperiodic_arcsec;
  const double dt = st.t_s - s_.t_start_gps_s;
  for (int h = 0; h < kHeadCount; ++h) {
    Vec3 theta;
    for (int a = 0; a < 3; ++a) {
      double np = 0.0;
      for (int k = 0; k < 4 && np_amp != 0.0; ++k) np += std::sin(kTwoPi * dt / np_period_[h][a][k] + np_phase_[h][a][k]);
      theta[a] = scale * s_.head_deformation[h][a].at(st.u_rad) + np_amp * np;
    }
    inst.q_body_from_sensor[h] =
        (math::toEigen(s_.mission.compensator.q_body_from_sensor[h]) * rotationVector(theta * kArcsecHost))
            .normalized();
  }
  const double cam[3] = {s_.camera_deformation[0].at(st.u_rad) * kArcsecHost,
                         s_.camera_deformation[1].at(st.u_rad) * kArcsecHost,
                         s_.camera_deformation[2].at(st.u_rad) * kArcsecHost};
  inst.q_body_from_cam =
      (truth_.bodyFromReference(inst.q_body_from_sensor) * math::datumRotation(cam).conjugate()).normalized();
  return inst;
}

uint16_t ScenarioModel::blinding(const State& st, const Quat& q_gcrs_from_sensor) const {
  const Vec3 b = math::boresightOf(q_gcrs_from_sensor);
  uint16_t bits = 0;
  const Vec3 sun = frames_.sunDirection(st.t_s);
  if (inSunlight(st.r_gcrs_m, st.t_s) &&
      std::acos(std::clamp(b.dot(sun), -1.0, 1.0)) < s_.sun_exclusion_deg * kDegHost) {
    bits |= star_status::kSunInFov;
  }
  const double rn = st.r_gcrs_m.norm();
  const double earth_radius_angle = std::asin(kEarthRadius / rn);
  const double from_nadir = std::acos(std::clamp(-b.dot(st.r_gcrs_m) / rn, -1.0, 1.0));
  if (from_nadir < earth_radius_angle + s_.earth_limb_margin_deg * kDegHost) bits |= star_status::kEarthInFov;
  return bits;
}

double ScenarioModel::rollAt(double t, double dt_s) const {
  // Manoeuvres are sorted and disjoint: the last one beginning at or before t + dt (the roll is
  // continuous at both ends of a manoeuvre, so the rounded sum picks the right one).
  const double tr = t + dt_s;
  auto it = std::upper_bound(manoeuvres_.begin(), manoeuvres_.end(), tr,
                             [](double x, const Manoeuvre& m) { return x < m.t_begin_s; });
  if (it == manoeuvres_.begin()) return 0.0;
  --it;
  if (tr > it->t_end_s) return 0.0;
  return it->rollAt(t, s_.swing_rate_deg_s * kDegHost, s_.swing_accel_deg_s2 * kDegHost, s_.swing_hold_s, dt_s);
}

void ScenarioModel::planManoeuvres() {
  manoeuvres_.clear();
  if (s_.sites.empty() || s_.swing_max_deg <= 0.0) return;
  struct Candidate {
    double t;
    size_t site;
    double roll;
  };
  std::vector<Candidate> cand;
  std::vector<Vec3> site_itrf, up_itrf;
  for (const Site& st : s_.sites) {
    const double lat = st.lat_deg * kDegHost, lon = st.lon_deg * kDegHost;
    site_itrf.push_back(geodeticToItrf(lat, lon, st.height_m));
    up_itrf.push_back(Vec3(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)));
  }
  const double step = 10.0;
  const double t0 = s_.t_start_gps_s;
  std::vector<double> prev(s_.sites.size(), 1e300), prev2(s_.sites.size(), 1e300);
  for (double t = t0; t <= t_end_; t += step) {
    Vec3 r, v;
    meanState(t, r, v);
    const Mat3 R = frames_.itrfFromGcrs(t);
    const Vec3 r_itrf = R * r;
    for (size_t k = 0; k < s_.sites.size(); ++k) {
      const double d = (site_itrf[k] - r_itrf).norm();
      if (prev[k] < prev2[k] && prev[k] < d && prev[k] < 2.0e6) {
        // Minimum at t - step: refine by a parabola through the three distances.
        const double den = prev2[k] - 2.0 * prev[k] + d;
        const double tc = t - step + (den > 0.0 ? 0.5 * step * (prev2[k] - d) / den : 0.0);
        State st{};
        meanState(tc, st.r_gcrs_m, st.v_gcrs_m_s);
        const Mat3 Rc = frames_.itrfFromGcrs(tc);
        const Vec3 site_gcrs = Rc.transpose() * site_itrf[k];
        const Vec3 up_gcrs = Rc.transpose() * up_itrf[k];
        const Vec3 sun = frames_.sunDirection(tc);
        const double sun_elev = std::asin(std::clamp(up_gcrs.dot(sun), -1.0, 1.0)) / kDegHost;
        const Quat q_nadir = nadirAttitude(st.r_gcrs_m, st.v_gcrs_m_s);
        const Vec3 los = q_nadir.conjugate() * (site_gcrs - st.r_gcrs_m);
        const double off_nadir = std::atan2(std::hypot(los.x(), los.y()), los.z()) / kDegHost;
        const std::vector<int>& plan = s_.sites[k].days;
        const int day = static_cast<int>(std::floor((tc - t0) / 86400.0)) + 1;
        const bool tasked = plan.empty() || std::find(plan.begin(), plan.end(), day) != plan.end();
        if (tasked && sun_elev >= s_.swing_min_sun_elevation_deg && off_nadir <= s_.swing_max_deg) {
          cand.push_back({tc, k, std::atan2(-los.y(), los.z())});
        }
      }
      prev2[k] = prev[k];
      prev[k] = d;
    }
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) { return a.t < b.t; });
  const double rate = s_.swing_rate_deg_s * kDegHost, accel = s_.swing_accel_deg_s2 * kDegHost;
  double free_after = t0;
  for (const Candidate& c : cand) {
    const double T = slewTime(std::fabs(c.roll), rate, accel);
    Manoeuvre m{s_.sites[c.site].name, c.t, c.roll, c.t - 0.5 * s_.swing_hold_s - T,
                c.t + 0.5 * s_.swing_hold_s + T};
    if (m.t_begin_s < free_after + 60.0 || m.t_end_s > t_end_) continue;  // busy, or cut by the end
    manoeuvres_.push_back(m);
    free_after = m.t_end_s;
  }
}

PoseFunction truthPose(const ScenarioModel& model) {
  return [&model](double t_epoch_gps_s, double dt_s) {
    const ScenarioModel::State st = model.stateAt(t_epoch_gps_s, dt_s);
    return CameraPose{st.r_gcrs_m, st.v_gcrs_m_s, st.q_gcrs_from_body, model.installationAt(st).q_body_from_cam};
  };
}

}  // namespace lfe::sim

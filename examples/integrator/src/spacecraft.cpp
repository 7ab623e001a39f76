#include "spacecraft.hpp"

#include <cmath>

#include "phase/phase.hpp"

namespace integrator {
namespace {

constexpr double kDeg = lfe::math::kPi / 180.0;
constexpr double kEarthMu_m3_s2 = 3.986004418e14;
constexpr double kOrbitRadius_m = 6378137.0 + 500e3;
constexpr double kInclination_rad = 97.4 * kDeg;
constexpr double kU0_rad = 10.0 * kDeg;                  // argument of latitude at the start
constexpr double kHeadOffset_s[lfe::kHeadCount] = {0.0, 0.021, 0.043};  // each head's time grid
constexpr double kGpsRate_hz = 1.0;
constexpr double kSkipTolerance_s = 1e-3;  // sample times near 1.4e9 s carry 2.4e-7 s of rounding

// Hamilton product a * b, scalar first.
lfe::WireQuat multiply(const lfe::WireQuat& a, const lfe::WireQuat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// Mean motion of the circular orbit [rad/s].
double orbitRate() { return std::sqrt(kEarthMu_m3_s2 / (kOrbitRadius_m * kOrbitRadius_m * kOrbitRadius_m)); }

}  // namespace

Spacecraft::Spacecraft() : next_{-1, -1, -1, -1}, seq_{0, 0, 0, 0} {
  const double azimuth_deg[lfe::kHeadCount] = {0.0, 110.0, 235.0};
  const double tilt = (180.0 - 40.0) * kDeg;  // boresight (sensor +Z) 40 deg from the zenith (-Z body)
  for (int h = 0; h < lfe::kHeadCount; ++h) {
    const double az = azimuth_deg[h] * kDeg;
    const SinCos half_az = sinCos(az / 2), half_tilt = sinCos(tilt / 2);
    const lfe::WireQuat rz{half_az.c, 0.0, 0.0, half_az.s};
    const lfe::WireQuat ry{half_tilt.c, 0.0, half_tilt.s, 0.0};
    q_body_from_sensor_[h] = multiply(rz, ry);
  }
}

lfe::CompensatorConfig Spacecraft::compensatorConfig() const {
  lfe::CompensatorConfig config = lfe::defaultCompensatorConfig();
  for (int h = 0; h < lfe::kHeadCount; ++h) config.q_body_from_sensor[h] = q_body_from_sensor_[h];
  return config;
}

double Spacecraft::argumentOfLatitude(double t_s) const {
  return lfe::wrapTwoPi(kU0_rad + orbitRate() * (t_s - kStartGps_s));
}

double Spacecraft::sampleTime(int sensor, int64_t n) const {
  if (sensor == lfe::kHeadCount) return kStartGps_s + static_cast<double>(n) / kGpsRate_hz;
  return kStartGps_s + kHeadOffset_s[sensor] + static_cast<double>(n) / kHeadRate_hz;
}

void Spacecraft::sense(double from_s, double to_s, Links& links) {
  for (int s = 0; s < kSensors; ++s) {
    for (double t = sampleTime(s, next_[s]); t < to_s; t = sampleTime(s, ++next_[s])) {
      if (t < from_s - kSkipTolerance_s) continue;
      if (s == lfe::kHeadCount) emitGps(t, links.gps); else emitHead(s, t, links.star_bus);
    }
  }
}

// The body is held fixed in J2000: each head sees its installation as its attitude.
void Spacecraft::emitHead(int head, double t_s, InputLink& bus) {
  lfe::StarSample sample{};
  sample.head = static_cast<lfe::Head>(head);
  sample.seq_count = seq_[head]++;
  sample.t_s = t_s;
  sample.q_j2000_from_sensor = q_body_from_sensor_[head];
  sample.status = lfe::star_status::kAttitudeValid | lfe::star_status::kTracking;
  sample.stars_tracked = 12;
  uint8_t packet[lfe::hal::kStarSampleBytes];
  const size_t n = lfe::hal::encodeStarSample(sample, packet, sizeof packet);
  if (n > 0) bus.push(packet, n);
}

// Circular orbit with the node on the J2000 x axis; ECEF = J2000 turned by the Earth's rotation
// (angle 0 at the start), velocity relative to the rotating frame, as a receiver reports it.
void Spacecraft::emitGps(double t_s, InputLink& link) {
  const double u = argumentOfLatitude(t_s);
  const double rate = orbitRate();
  const SinCos i = sinCos(kInclination_rad), su = sinCos(u);
  const double r_i[3] = {kOrbitRadius_m * su.c, kOrbitRadius_m * su.s * i.c, kOrbitRadius_m * su.s * i.s};
  const double v_i[3] = {-kOrbitRadius_m * rate * su.s, kOrbitRadius_m * rate * su.c * i.c,
                         kOrbitRadius_m * rate * su.c * i.s};
  const double theta = lfe::kEarthRate_rad_s * (t_s - kStartGps_s);
  const SinCos earth = sinCos(theta);
  const double c = earth.c, s = earth.s;
  // v relative to the rotating frame: v_i - omega_E x r_i, then both turned by -theta about z.
  const double w = lfe::kEarthRate_rad_s;
  const double v_rel[3] = {v_i[0] + w * r_i[1], v_i[1] - w * r_i[0], v_i[2]};
  lfe::GpsFix fix{};
  fix.seq_count = seq_[lfe::kHeadCount]++;
  fix.t_s = t_s;
  fix.r_ecef_m[0] = c * r_i[0] + s * r_i[1];
  fix.r_ecef_m[1] = -s * r_i[0] + c * r_i[1];
  fix.r_ecef_m[2] = r_i[2];
  fix.v_ecef_m_s[0] = c * v_rel[0] + s * v_rel[1];
  fix.v_ecef_m_s[1] = -s * v_rel[0] + c * v_rel[1];
  fix.v_ecef_m_s[2] = v_rel[2];
  fix.status = lfe::gps_status::kFixValid;
  fix.sats_used = 9;
  uint8_t packet[lfe::hal::kGpsFixBytes];
  const size_t n = lfe::hal::encodeGpsFix(fix, packet, sizeof packet);
  if (n > 0) link.push(packet, n);
}

}  // namespace integrator

// The other end of the input links: a small spacecraft that the example's sensors observe. A
// circular orbit (inclination 97.4 deg, 500 km), the body held fixed in J2000, three star-tracker
// heads at their nominal installations sampling at 10 Hz on their own time grids, a GPS receiver
// at 1 Hz. Each sample is encoded with the hal codec and put on its link, as the hardware would.
#pragma once

#include <cstdint>

#include "board_ports.hpp"
#include "common/types.hpp"
#include "compensator/compensator.hpp"
#include "math/trig.hpp"

namespace integrator {

// The example's trigonometry is lfe's own (fsw/math/trig.hpp): the same bits on every target, and
// no libm transcendental (glibc's for 32-bit PowerPC traps under qemu-ppc, which runs the example
// in make target-test).
struct SinCos {
  double s, c;
};
inline SinCos sinCos(double x_rad) {
  SinCos r{0.0, 1.0};
  lfe::math::sinCos(x_rad, r.s, r.c);
  return r;
}

constexpr double kStartGps_s = 1400000000.0;  // [s GPS] 2024-05-18
constexpr double kHeadRate_hz = 10.0;

class Spacecraft {
 public:
  Spacecraft();

  // The heads' installations (body from sensor): 40 deg from the zenith at azimuths 0, 110 and
  // 235 deg, for the compensator's configuration.
  lfe::CompensatorConfig compensatorConfig() const;

  // Argument of latitude [rad] at t_s (the truth the board's phase must find from the GPS fixes).
  double argumentOfLatitude(double t_s) const;

  // Puts on the links every sample measured in [from_s, to_s): star samples of each head, GPS
  // fixes. Samples before from_s that were not sensed yet are skipped (the sensors were off).
  void sense(double from_s, double to_s, Links& links);

 private:
  // Sensor s (heads 0-2, GPS 3) samples at kStartGps_s + offset + n / rate, n from -1; next_[s]
  // is the n of its next sample. Times come from n, not from a sum of periods.
  static constexpr int kSensors = lfe::kHeadCount + 1;
  double sampleTime(int sensor, int64_t n) const;
  void emitHead(int head, double t_s, InputLink& bus);
  void emitGps(double t_s, InputLink& link);

  lfe::WireQuat q_body_from_sensor_[lfe::kHeadCount];
  int64_t next_[kSensors];
  uint16_t seq_[kSensors];
};

}  // namespace integrator

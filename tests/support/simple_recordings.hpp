// Simple-scenario recordings for the ground chain's tests (tests/ground/series, tests/ground/fit):
// a short deformation scenario, its series options, packet boundaries. No CppUTest macros here:
// include before it.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/simple_scenario.hpp"
#include "io/mission.hpp"
#include "series/ground_series.hpp"
#include "support/files.hpp"

namespace lfe::test {

constexpr double kArcsecPerRad = 648000.0 / M_PI;

// A fresh directory for one test's recording.
inline std::string recordingDir() { return tempDir("lfe-ground"); }

inline void removeDir(const std::string& dir) {
  if (std::system(("rm -rf '" + dir + "'").c_str()) != 0) throw std::runtime_error("cannot remove " + dir);
}

inline std::vector<uint8_t> slurpBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

inline void spit(const std::string& path, const uint8_t* p, size_t n) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n));
  if (!f.good()) throw std::runtime_error("cannot write " + path);
}

inline double orbitPeriod(const lfe::sim::SimpleScenario& s) {
  const double a = 6378137.0 + s.altitude_m;
  return 2.0 * M_PI * std::sqrt(a * a * a / 3.986004418e14);
}

// The default deformation over `orbits` whole orbits, heads at 4 Hz and the board's cycle (the
// truth's grid) at 2 Hz: fast to write, read and replay.
inline lfe::sim::SimpleScenario scenario(double orbits, double noise_cross, double noise_roll, uint64_t seed) {
  lfe::sim::SimpleScenario s = lfe::sim::defaultSimpleScenario();
  s.duration_s = std::floor(orbits * orbitPeriod(s));
  s.head_rate_hz = 4.0;
  s.mission.cycle_period_s = 0.5;
  s.noise_cross_arcsec = noise_cross;
  s.noise_roll_arcsec = noise_roll;
  s.seed = seed;
  return s;
}

inline lfe::sim::GroundSeriesOptions seriesOptions(const std::string& dir) {
  lfe::sim::GroundSeriesOptions o;
  o.telemetry_paths = {dir + "/telemetry.bin"};
  o.mission = lfe::sim::loadMission(dir + "/mission.json");
  return o;
}

// Packet boundaries of a recording (every packet's length from its primary header).
inline std::vector<size_t> packetStarts(const std::vector<uint8_t>& b) {
  std::vector<size_t> starts;
  for (size_t i = 0; i + 6 <= b.size(); i += ((static_cast<size_t>(b[i + 4]) << 8) | b[i + 5]) + 7u) {
    starts.push_back(i);
  }
  return starts;
}

// The mode sets the fits estimate against the reference BC.
constexpr lfe::SetId kFitted[] = {lfe::SetId::AB, lfe::SetId::AC, lfe::SetId::A, lfe::SetId::B, lfe::SetId::C};

}  // namespace lfe::test

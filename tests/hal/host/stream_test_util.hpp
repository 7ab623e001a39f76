// Helpers shared by the host recorded-stream tests: packets made with our encoders, a recording
// file from them, and draining a port.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "codec/packets.hpp"
#include "host/recorded_stream.hpp"

// CppUTest after the standard headers: its leak detector redefines new.
#include <CppUTest/TestHarness.h>

namespace stream_test {

inline std::vector<uint8_t> star(int head, double t) {
  lfe::StarSample s{static_cast<lfe::Head>(head), 0, t, lfe::WireQuat{1, 0, 0, 0},
                    lfe::star_status::kAttitudeValid, 5};
  std::vector<uint8_t> b(lfe::hal::kStarSampleBytes);
  CHECK_EQUAL(b.size(), lfe::hal::encodeStarSample(s, b.data(), b.size()));
  return b;
}

inline std::vector<uint8_t> gps(double t) {
  lfe::GpsFix g{};
  g.t_s = t;
  g.r_ecef_m[0] = 6.9e6;
  g.v_ecef_m_s[1] = 7.6e3;
  g.status = lfe::gps_status::kFixValid;
  std::vector<uint8_t> b(lfe::hal::kGpsFixBytes);
  CHECK_EQUAL(b.size(), lfe::hal::encodeGpsFix(g, b.data(), b.size()));
  return b;
}

// A temporary recording holding the parts back to back; returns its path.
inline std::string writeFile(const std::vector<std::vector<uint8_t>>& parts) {
  char name[] = "/tmp/lfe-stream-XXXXXX";
  const int fd = mkstemp(name);
  CHECK(fd >= 0);
  std::FILE* f = fdopen(fd, "wb");
  for (const auto& p : parts) std::fwrite(p.data(), 1, p.size(), f);
  std::fclose(f);
  return name;
}

// Star-sensor packets the stream delivers now.
inline int drainStar(lfe::hal::host::RecordedStream& s) {
  uint8_t buf[512];
  size_t len = 0;
  int n = 0;
  while (s.popStar(buf, sizeof buf, len) == lfe::hal::PortStatus::Ok) ++n;
  return n;
}

}  // namespace stream_test

// Cycle runner (docs/design/runner.md, RUN-001..003): ports -> codec -> compensator -> TM.
// Expected values are counted by hand from the packets the test builds.
#include <cstring>
#include <vector>

#include "codec/packets.hpp"
#include "compensator/compensator.hpp"
#include "math/rotation.hpp"
#include "runner/cycle_runner.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

constexpr double kT0 = 1400000000.0;

struct QueuePort final : public lfe::hal::StarSensorPort, public lfe::hal::GpsPort {
  std::vector<std::vector<uint8_t>> packets;
  size_t next = 0;
  bool fail = false;
  lfe::hal::PortStatus receive(uint8_t* buf, size_t cap, size_t& len) override {
    if (fail) return lfe::hal::PortStatus::Error;
    if (next >= packets.size()) return lfe::hal::PortStatus::Empty;
    len = packets[next].size() < cap ? packets[next].size() : cap;
    std::memcpy(buf, packets[next].data(), len);
    ++next;
    return lfe::hal::PortStatus::Ok;
  }
};

struct Sink final : public lfe::hal::TelemetrySink {
  std::vector<std::vector<uint8_t>> sent;
  lfe::hal::PortStatus answer = lfe::hal::PortStatus::Ok;
  lfe::hal::PortStatus send(const uint8_t* p, size_t n) override {
    sent.emplace_back(p, p + n);
    return answer;
  }
};

std::vector<uint8_t> starPacket(lfe::Head head, double t, const lfe::WireQuat& q) {
  lfe::StarSample s{head, 0, t, q, lfe::star_status::kAttitudeValid, 9};
  std::vector<uint8_t> b(lfe::hal::kStarSampleBytes);
  CHECK_EQUAL(b.size(), lfe::hal::encodeStarSample(s, b.data(), b.size()));
  return b;
}

// Three heads 40 deg from zenith at azimuths 0, 110, 235 deg: Rz(az) Ry(180 deg - tilt), the
// ICD's yaw/pitch rotation (the runner test needs valid installations, not particular ones).
lfe::CompensatorConfig makeConfig() {
  lfe::CompensatorConfig c = lfe::defaultCompensatorConfig();
  const double deg = lfe::math::kPi / 180.0;
  const double az[3] = {0.0, 110.0, 235.0};
  for (int h = 0; h < 3; ++h) {
    const double angles[3] = {az[h] * deg, 0.0, (180.0 - 40.0) * deg};
    c.q_body_from_sensor[h] = lfe::math::toWire(lfe::math::datumRotation(angles));
  }
  return c;
}

struct Rig {
  lfe::CompensatorConfig config = makeConfig();
  lfe::Compensator comp;
  QueuePort star, gps;
  Sink sink;
  Rig() { CHECK(comp.configure(config) == lfe::ConfigStatus::Ok); }
  lfe::WireQuat q(int h) const { return config.q_body_from_sensor[h]; }  // body = J2000
};

}  // namespace

TEST_GROUP(CycleRunner){};

// RUN-001: good packets reach the compensator; a refused packet is counted with the source its
// APID names (head B here), one with an unreadable header as Unknown.
TEST(CycleRunner, DecodeAndAccount) {
  Rig r;
  for (int k = 0; k < 3; ++k) {
    for (int h = 0; h < 3; ++h) r.star.packets.push_back(starPacket(static_cast<lfe::Head>(h), kT0 + 0.1 * k, r.q(h)));
  }
  std::vector<uint8_t> bad = starPacket(lfe::Head::B, kT0 + 0.3, r.q(1));
  bad[20] ^= 0x01;  // payload bit flip: CRC fails, APID still readable
  r.star.packets.push_back(bad);
  r.star.packets.push_back({0xFF, 0xFF, 0xFF});  // not even a header
  lfe::hal::CycleRunner runner(r.comp, r.star, r.gps, r.sink, 1);
  lfe::CycleOutput out{};
  runner.runCycle(kT0 + 0.15, out);
  const lfe::CompensatorCounters& c = r.comp.counters();
  CHECK_EQUAL(3u, c.accepted[0]);
  CHECK_EQUAL(3u, c.accepted[1]);
  CHECK_EQUAL(3u, c.accepted[2]);
  CHECK_EQUAL(1u, c.rejected[1][static_cast<int>(lfe::Reject::BadCrc)]);
  CHECK_EQUAL(1u, c.rejected[4][static_cast<int>(lfe::Reject::Truncated)]);
  CHECK(out.mode == lfe::Mode::ABC);
  // Body = J2000 by construction, no table: the camera attitude is the identity.
  CHECK(lfe::math::angleBetween(lfe::math::toEigen(out.q_j2000_from_cam), lfe::Quat::Identity()) < 1e-12);
}

// RUN-003: one attitude TM per cycle, one diagnostics TM every n; both decode with the codec and
// carry the cycle's values; a sink's Retry and Error are counted.
TEST(CycleRunner, TelemetryCadenceAndContent) {
  Rig r;
  lfe::hal::CycleRunner runner(r.comp, r.star, r.gps, r.sink, 3);
  lfe::CycleOutput out{};
  for (int k = 0; k < 6; ++k) runner.runCycle(kT0 + 0.1 * k, out);
  CHECK_EQUAL(6u + 2u, r.sink.sent.size());  // diagnostics at cycles 0 and 3
  lfe::hal::AttitudeTm att{};
  CHECK(lfe::hal::decodeAttitudeTm(r.sink.sent.back().data(), r.sink.sent.back().size(), att) == lfe::Reject::None);
  DOUBLES_EQUAL(kT0 + 0.5, att.t_s, 1e-6);
  CHECK_EQUAL(5, att.seq_count);  // sixth attitude packet
  CHECK_EQUAL(lfe::out_flags::kNoTable | lfe::out_flags::kPhaseUnavailable, att.flags);
  lfe::hal::DiagnosticsTm diag{};
  const auto& d = r.sink.sent[5];  // cycle 3: att(0) diag att(1) att(2) att(3) diag
  CHECK(lfe::hal::decodeDiagnosticsTm(d.data(), d.size(), diag) == lfe::Reject::None);
  CHECK_EQUAL(1, diag.seq_count);
  r.sink.answer = lfe::hal::PortStatus::Retry;
  runner.runCycle(kT0 + 0.6, out);  // cycle 6: attitude + diagnostics, both refused with Retry
  r.sink.answer = lfe::hal::PortStatus::Error;
  runner.runCycle(kT0 + 0.7, out);  // cycle 7: attitude only, Error
  CHECK_EQUAL(8u, runner.counters().tm_sent);
  CHECK_EQUAL(2u, runner.counters().tm_retry);
  CHECK_EQUAL(1u, runner.counters().tm_errors);
}

// RUN-002: at most kMaxPacketsPerPort per port per cycle; the rest waits (nothing lost) and the
// hit is counted. A port Error is counted and ends that port's drain for the cycle.
TEST(CycleRunner, BoundedDrain) {
  Rig r;
  const int n = lfe::hal::CycleRunner::kMaxPacketsPerPort + 10;
  for (int k = 0; k < n; ++k) r.star.packets.push_back(starPacket(lfe::Head::A, kT0 + 0.01 * k, r.q(0)));
  lfe::hal::CycleRunner runner(r.comp, r.star, r.gps, r.sink, 0);
  lfe::CycleOutput out{};
  runner.runCycle(kT0 + 0.5, out);
  CHECK_EQUAL(static_cast<size_t>(lfe::hal::CycleRunner::kMaxPacketsPerPort), r.star.next);
  CHECK_EQUAL(1u, runner.counters().drain_limit_hits);
  runner.runCycle(kT0 + 0.6, out);
  CHECK_EQUAL(static_cast<size_t>(n), r.star.next);
  CHECK_EQUAL(static_cast<uint32_t>(n), r.comp.counters().accepted[0]);
  r.gps.fail = true;
  runner.runCycle(kT0 + 0.7, out);
  CHECK_EQUAL(1u, runner.counters().port_errors);
  CHECK_EQUAL(3u, r.sink.sent.size());  // diagnostics off (n = 0): attitude only
}

// Host recorded-telemetry stream (docs/design/runner.md, RUN-004).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "codec/packets.hpp"
#include "host/recorded_stream.hpp"
#include "stream_test_util.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

using stream_test::drainStar;
using stream_test::gps;
using stream_test::star;
using stream_test::writeFile;

}  // namespace

TEST_GROUP(RecordedStream){};

// RUN-004: packets are demultiplexed by APID and gated by the horizon.
TEST(RecordedStream, DemuxAndHorizon) {
  const std::string path = writeFile({star(0, 100.0), gps(100.0), star(1, 100.05), star(2, 100.2)});
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK(s.open(path, err));
  double t0 = 0;
  CHECK(s.firstTime(t0));
  DOUBLES_EQUAL(100.0, t0, 1e-7);
  s.setHorizon(100.1);
  CHECK_EQUAL(2, drainStar(s));
  uint8_t buf[512];
  size_t len = 0;
  CHECK(s.popGps(buf, sizeof buf, len) == lfe::hal::PortStatus::Ok);
  CHECK_EQUAL(lfe::hal::kGpsFixBytes, len);
  CHECK(s.popGps(buf, sizeof buf, len) == lfe::hal::PortStatus::Empty);
  CHECK_FALSE(s.exhausted());
  s.setHorizon(100.3);
  CHECK_EQUAL(1, drainStar(s));
  CHECK(s.exhausted());
  CHECK_EQUAL(4u, s.stats().packets_read);
  std::remove(path.c_str());
}

// RUN-004: bytes that cannot start a packet are skipped and counted; a cut last packet is
// still delivered (the decoder then rejects it as truncated).
TEST(RecordedStream, ResyncAndTruncatedTail) {
  std::vector<uint8_t> junk = {0xE0, 0xFF, 0xE1};  // version bits != 0: cannot start a packet
  std::vector<uint8_t> cut = star(0, 101.0);
  cut.resize(20);
  const std::string path = writeFile({star(0, 100.0), junk, star(0, 100.1), cut});
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK(s.open(path, err));
  s.setHorizon(1e9);
  uint8_t buf[512];
  size_t len = 0;
  int n = 0;
  lfe::StarSample out{};
  int truncated = 0;
  while (s.popStar(buf, sizeof buf, len) == lfe::hal::PortStatus::Ok) {
    ++n;
    truncated += lfe::hal::decodeStarSample(buf, len, out) == lfe::Reject::Truncated;
  }
  CHECK_EQUAL(3, n);
  CHECK_EQUAL(1, truncated);
  CHECK_EQUAL(3u, s.stats().bytes_skipped);
  CHECK_EQUAL(1u, s.stats().truncated_tail);
  CHECK(s.exhausted());
  std::remove(path.c_str());
}

// RUN-004: a time tag far beyond the horizon (corrupt or wrong) is not held back for ever.
TEST(RecordedStream, FarFutureDeliveredInOrder) {
  const std::string path = writeFile({star(0, 100.0), star(0, 5e8), star(0, 100.2)});
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK(s.open(path, err));
  s.setHorizon(100.0);
  CHECK_EQUAL(2, drainStar(s));  // the far-future packet is delivered in arrival order
  s.setHorizon(100.3);
  CHECK_EQUAL(1, drainStar(s));
  std::remove(path.c_str());
}

TEST(RecordedStream, MissingFileIsAnError) {
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK_FALSE(s.open("/nonexistent/x.bin", err));
  CHECK(err.find("/nonexistent/x.bin") != std::string::npos);
}

// RUN-004: a far time tag confirmed by the packet after it is a gap: it waits for the horizon
// (and the replay jumps, nextTime); a far tag with a bad CRC is not trusted: delivered at once.
TEST(RecordedStream, GapWaitsBadCrcDoesNot) {
  std::vector<uint8_t> bad = star(1, 9e8);
  bad[40] ^= 0x10;  // payload flip: CRC fails, so its time tag is not used for gating
  const std::string path = writeFile({star(0, 100.0), bad, star(0, 300.0), star(0, 300.1)});
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK(s.open(path, err));
  s.setHorizon(100.5);
  CHECK_EQUAL(2, drainStar(s));  // 100.0 and the untrusted one
  double t_next = 0.0;
  CHECK(s.nextTime(t_next));
  DOUBLES_EQUAL(300.0, t_next, 1e-6);
  CHECK_FALSE(s.exhausted());
  s.setHorizon(300.2);
  CHECK_EQUAL(2, drainStar(s));
  CHECK(s.exhausted());
  std::remove(path.c_str());
}

// RUN-004: a corrupted length field costs only its own packet: the framer refuses a length that
// does not match the APID's packet size, skips to the next packet and counts every skipped byte.
TEST(RecordedStream, CorruptLengthLosesOnePacket) {
  std::vector<uint8_t> broken = star(0, 100.1);
  broken[5] = 0x0F;  // length field 15 instead of 44
  const std::string path = writeFile({star(0, 100.0), broken, star(0, 100.2), gps(100.2), star(0, 100.3)});
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK(s.open(path, err));
  s.setHorizon(1e9);
  CHECK_EQUAL(3, drainStar(s));
  uint8_t buf[512];
  size_t len = 0;
  CHECK(s.popGps(buf, sizeof buf, len) == lfe::hal::PortStatus::Ok);
  CHECK(s.exhausted());
  CHECK_EQUAL(lfe::hal::kStarSampleBytes, s.stats().bytes_skipped);
  CHECK_EQUAL(s.stats().bytes_read, s.stats().bytes_framed + s.stats().bytes_skipped);
  std::remove(path.c_str());
}

namespace {

// About 3.3 MB of star and GPS packets (several read chunks) with junk octets at a few places,
// one of them on a chunk boundary. Kept flat (one buffer, offsets): few allocations.
struct BigRecording {
  std::vector<uint8_t> bytes;       // the expected packets, in arrival order, back to back
  std::vector<size_t> offset;       // of each packet in bytes
  std::vector<uint8_t> is_gps;      // of each packet
  std::string path;
  uint64_t junk = 0;
  size_t size() const { return offset.size(); }
  size_t length(size_t i) const { return is_gps[i] ? lfe::hal::kGpsFixBytes : lfe::hal::kStarSampleBytes; }
};

BigRecording bigRecording() {
  constexpr int kPackets = 60000;
  BigRecording r;
  r.bytes.reserve(kPackets * lfe::hal::kGpsFixBytes);
  std::vector<uint8_t> file;
  file.reserve(kPackets * lfe::hal::kGpsFixBytes);
  const uint8_t junk[3] = {0xE0, 0x01, 0xFF};  // cannot start a packet
  for (int k = 0; k < kPackets; ++k) {
    const double t = 1000.0 + 0.1 * k;
    const std::vector<uint8_t> p = (k % 10 == 9) ? gps(t) : star(k % 3, t);
    r.offset.push_back(r.bytes.size());
    r.is_gps.push_back(k % 10 == 9);
    r.bytes.insert(r.bytes.end(), p.begin(), p.end());
    file.insert(file.end(), p.begin(), p.end());
    if (k % 20011 == 7 || (file.size() < (1u << 20) && file.size() + 60 > (1u << 20))) {
      file.insert(file.end(), junk, junk + 3);
      r.junk += 3;
    }
  }
  r.path = writeFile({file});
  return r;
}

// Pops everything both ports hold now, checking each packet's octets against the expected next
// one of its port.
void drainBoth(lfe::hal::host::RecordedStream& s, const BigRecording& r, size_t& next_star,
               size_t& next_gps) {
  uint8_t buf[512];
  size_t len = 0;
  auto advance = [&](size_t& i, bool want_gps) {
    while (i < r.size() && (r.is_gps[i] != 0) != want_gps) ++i;
  };
  auto same = [&](size_t i) {
    return i < r.size() && len == r.length(i) && std::memcmp(buf, &r.bytes[r.offset[i]], len) == 0;
  };
  while (s.popGps(buf, sizeof buf, len) == lfe::hal::PortStatus::Ok) {
    advance(next_gps, true);
    CHECK(same(next_gps));
    ++next_gps;
  }
  while (s.popStar(buf, sizeof buf, len) == lfe::hal::PortStatus::Ok) {
    advance(next_star, false);
    CHECK(same(next_star));
    ++next_star;
  }
}

}  // namespace

// RUN-004: framing over the read window: packets served cycle by cycle across many read chunks,
// and resynchronisation on a chunk boundary, deliver every packet's octets unchanged and in
// order, and account for every byte.
TEST(RecordedStream, ManyChunksCycleByCycle) {
  const BigRecording r = bigRecording();
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK(s.open(r.path, err));
  size_t next_star = 0, next_gps = 0;
  double t0 = 0.0;
  CHECK(s.firstTime(t0));
  for (double t = t0; !s.exhausted(); t += 0.1) {
    s.setHorizon(t + 0.05);
    drainBoth(s, r, next_star, next_gps);
  }
  CHECK_EQUAL(r.size(), s.stats().packets_read);
  CHECK_EQUAL(r.junk, s.stats().bytes_skipped);
  CHECK_EQUAL(s.fileBytes(), s.stats().bytes_read);
  CHECK_EQUAL(s.stats().bytes_read, s.stats().bytes_framed + s.stats().bytes_skipped);
  CHECK_EQUAL(r.size() / 10u, s.stats().packets_to_gps_port);
  std::remove(r.path.c_str());
}

// RUN-004: queued packets keep their octets while later chunks are read: with the horizon beyond
// the end, one pop frames the whole file into the queues; every packet still comes out intact.
TEST(RecordedStream, QueuedPacketsSurviveLaterChunks) {
  const BigRecording r = bigRecording();
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK(s.open(r.path, err));
  s.setHorizon(1e9);
  size_t next_star = 0, next_gps = 0;
  drainBoth(s, r, next_star, next_gps);
  CHECK(s.exhausted());
  CHECK_EQUAL(r.size(), s.stats().packets_read);
  CHECK_EQUAL(r.size() / 10u, s.stats().packets_to_gps_port);
  CHECK_EQUAL(r.size() - r.size() / 10u, s.stats().packets_to_star_port);
  std::remove(r.path.c_str());
}

// RUN-004: one port drained every cycle and the other only now and then (its packets wait while
// the first port's move on and the read window and the span ring wrap): both still get every
// packet intact, in order.
TEST(RecordedStream, PortsDrainedAtDifferentPaces) {
  const BigRecording r = bigRecording();
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK(s.open(r.path, err));
  size_t next_star = 0, next_gps = 0;
  uint8_t buf[512];
  size_t len = 0;
  double t0 = 0.0;
  CHECK(s.firstTime(t0));
  int cycle = 0;
  for (double t = t0; !s.exhausted(); t += 0.1, ++cycle) {
    s.setHorizon(t + 0.05);
    while (s.popGps(buf, sizeof buf, len) == lfe::hal::PortStatus::Ok) {
      while (next_gps < r.size() && r.is_gps[next_gps] == 0) ++next_gps;
      CHECK(next_gps < r.size() && len == r.length(next_gps) &&
            std::memcmp(buf, &r.bytes[r.offset[next_gps]], len) == 0);
      ++next_gps;
    }
    if (cycle % 4000 == 3999) drainBoth(s, r, next_star, next_gps);
  }
  CHECK_EQUAL(r.size(), s.stats().packets_read);
  CHECK_EQUAL(r.size() / 10u, s.stats().packets_to_gps_port);
  std::remove(r.path.c_str());
}

// Host recorded-telemetry stream: frames of other APIDs and resynchronisation (docs/design/runner.md,
// RUN-004). Found by the fault campaign (docs/design/faults.md, bit_flip_every_octet_star): while
// the framer skipped a star packet with a flipped version bit, octets inside it passed for the
// header of a foreign-APID frame whose CRC-16 happened to match (about one candidate position in
// 65,536 does), and that 2,312-octet frame swallowed 45 good packets.
#include <cstdio>
#include <string>
#include <vector>

#include "codec/crc16.hpp"
#include "codec/packets.hpp"
#include "host/recorded_stream.hpp"
#include "stream_test_util.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

using stream_test::drainStar;
using stream_test::star;
using stream_test::writeFile;

// A frame of APID 0x400 (not ours) of `total` octets: primary header, two free octets, then the
// given octets, with the free octets chosen so that the frame's CRC-16 (its last two octets, which
// belong to `tail`) checks: what chance produced in the campaign, made certain here.
std::vector<uint8_t> foreignHeaderMatching(const std::vector<uint8_t>& tail) {
  const size_t total = 8 + tail.size();
  std::vector<uint8_t> f = {0x04, 0x00, 0xC0, 0x00, static_cast<uint8_t>((total - 7) >> 8),
                            static_cast<uint8_t>((total - 7) & 0xFF), 0x00, 0x00};
  std::vector<uint8_t> frame(f);
  frame.insert(frame.end(), tail.begin(), tail.end());
  const uint16_t stored = static_cast<uint16_t>((frame[total - 2] << 8) | frame[total - 1]);
  for (uint32_t v = 0; v < 65536u; ++v) {
    frame[6] = static_cast<uint8_t>(v >> 8);
    frame[7] = static_cast<uint8_t>(v & 0xFF);
    if (lfe::hal::crc16Ccitt(frame.data(), total - 2) == stored) {
      f[6] = frame[6];
      f[7] = frame[7];
      return f;
    }
  }
  FAIL("no matching octets");
  return f;
}

}  // namespace

TEST_GROUP(RecordedStreamResync){};

// RUN-004: a packet of another APID is framed when its CRC checks (it reaches the star port,
// where the codec rejects it as wrong_apid and the board counts it).
TEST(RecordedStreamResync, ForeignPacketWithGoodCrcIsFramed) {
  std::vector<uint8_t> foreign = {0x04, 0x00, 0xC0, 0x00, 0x00, 0x03, 0xAB, 0xCD, 0x00, 0x00};
  const uint16_t crc = lfe::hal::crc16Ccitt(foreign.data(), 8);
  foreign[8] = static_cast<uint8_t>(crc >> 8);
  foreign[9] = static_cast<uint8_t>(crc & 0xFF);
  const std::string path = writeFile({star(0, 100.0), foreign, star(0, 100.1)});
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK(s.open(path, err));
  s.setHorizon(1e9);
  CHECK_EQUAL(3, drainStar(s));
  CHECK_EQUAL(0u, s.stats().bytes_skipped);
  std::remove(path.c_str());
}

// RUN-004: while resynchronising (after a skipped octet, until a frame of ours), a CRC-16 match
// alone does not make a frame: the false frame's octets are skipped and the good packets inside
// it are delivered.
TEST(RecordedStreamResync, FalseForeignFrameDoesNotSwallowGoodPackets) {
  const std::vector<uint8_t> p1 = star(1, 100.1), p2 = star(2, 100.2);
  std::vector<uint8_t> tail(p1);
  tail.insert(tail.end(), p2.begin(), p2.end());
  const std::vector<uint8_t> header = foreignHeaderMatching(tail);
  const std::vector<uint8_t> junk = {0xE0};  // version bits != 0: cannot start a packet
  const std::string path = writeFile({star(0, 100.0), junk, header, p1, p2});
  lfe::hal::host::RecordedStream s;
  std::string err;
  CHECK(s.open(path, err));
  s.setHorizon(1e9);
  CHECK_EQUAL(3, drainStar(s));  // star(0), p1, p2: nothing swallowed
  CHECK_EQUAL(3u, s.stats().packets_read);
  CHECK_EQUAL(junk.size() + header.size(), s.stats().bytes_skipped);
  CHECK_EQUAL(s.stats().bytes_read, s.stats().bytes_framed + s.stats().bytes_skipped);
  CHECK(s.exhausted());
  std::remove(path.c_str());
}

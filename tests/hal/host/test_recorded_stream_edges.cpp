// Host recorded-telemetry stream and TM sinks: the edges of the time gating and the file errors
// (docs/design/runner.md RUN-004, docs/architecture.md "Host replay timing"), each against what
// those documents say should happen.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "codec/packets.hpp"
#include "host/recorded_stream.hpp"
#include "stream_test_util.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

using lfe::hal::host::RecordedStream;

using stream_test::drainStar;
using stream_test::star;

// The recording of a test, removed with it.
class TempStream {
 public:
  explicit TempStream(const std::vector<std::vector<uint8_t>>& parts) : path_(stream_test::writeFile(parts)) {}
  ~TempStream() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

TEST_GROUP(RecordedStreamEdges){};

// RUN-004: a far time tag that is the file's last packet has nothing to confirm it as a gap: a
// single wrong tag, delivered at once (in arrival order) for the board's checks to refuse.
TEST(RecordedStreamEdges, FarTagAtEndOfFileIsDeliveredAtOnce) {
  TempStream f({star(0, 100.0), star(1, 100.1), star(2, 9e8)});
  RecordedStream s;
  std::string err;
  CHECK(s.open(f.path(), err));
  s.setHorizon(100.2);
  CHECK_EQUAL(3, drainStar(s));
  CHECK(s.exhausted());
}

// RUN-004: a far tag followed by a packet whose CRC fails (no trusted tag) or by a trusted tag
// more than kGapS away from it is not a gap either: delivered at once.
TEST(RecordedStreamEdges, FarTagNotConfirmedIsDeliveredAtOnce) {
  std::vector<uint8_t> untrusted = star(1, 9e8);
  untrusted[20] ^= 0x04;  // CRC fails: its tag is not used
  TempStream f({star(0, 100.0), star(0, 9e8), untrusted, star(0, 5e8), star(0, 100.3)});
  RecordedStream s;
  std::string err;
  CHECK(s.open(f.path(), err));
  s.setHorizon(100.1);
  // 100.0; 9e8 (next untrusted); the untrusted one; 5e8 (next is 100.3: far from it).
  CHECK_EQUAL(4, drainStar(s));
  s.setHorizon(100.4);
  CHECK_EQUAL(1, drainStar(s));
  CHECK(s.exhausted());
  CHECK_EQUAL(5u, s.stats().packets_read);
  CHECK_EQUAL(5u, s.stats().packets_to_star_port);
}

// nextTime gives where a replay resumes only when both ports are empty.
TEST(RecordedStreamEdges, NextTimeOnlyWithEmptyPorts) {
  TempStream f({star(0, 100.0), star(0, 300.0), star(0, 300.1)});
  RecordedStream s;
  std::string err;
  CHECK(s.open(f.path(), err));
  double first = 0.0;
  CHECK(s.firstTime(first));
  DOUBLES_EQUAL(100.0, first, 1e-6);
  s.setHorizon(100.0);
  double t = 0.0;
  uint8_t buf[512];
  size_t len = 0;
  // The packet at 100.0 is waiting at the star port: no resume time yet.
  CHECK(s.popGps(buf, sizeof buf, len) == lfe::hal::PortStatus::Empty);
  CHECK_FALSE(s.nextTime(t));
  CHECK_EQUAL(1, drainStar(s));
  CHECK(s.nextTime(t));
  DOUBLES_EQUAL(300.0, t, 1e-6);
}

// A file without a single trusted time tag: firstTime is false and every packet is still
// delivered (queued for the first cycle).
TEST(RecordedStreamEdges, NoTrustedTimeTag) {
  std::vector<uint8_t> a = star(0, 100.0);
  std::vector<uint8_t> b = star(1, 100.1);
  a[30] ^= 0x01;
  b[30] ^= 0x01;
  TempStream f({a, b});
  RecordedStream s;
  std::string err;
  CHECK(s.open(f.path(), err));
  double t = 0.0;
  CHECK_FALSE(s.firstTime(t));
  CHECK_EQUAL(2, drainStar(s));
  CHECK(s.exhausted());
}

// FileTelemetrySink: an unwritable path is an error naming it; without a file TM is counted and
// discarded; a failing write is reported as PortStatus::Error.
TEST(RecordedStreamEdges, TelemetrySinkErrors) {
  lfe::hal::host::FileTelemetrySink bad;
  std::string err;
  CHECK_FALSE(bad.open("/nonexistent-dir/tm.bin", err));
  CHECK(err.find("/nonexistent-dir/tm.bin") != std::string::npos);

  lfe::hal::host::FileTelemetrySink none;
  const uint8_t packet[4] = {1, 2, 3, 4};
  CHECK(none.send(packet, sizeof packet) == lfe::hal::PortStatus::Ok);
  CHECK_EQUAL(1u, none.packets());

  lfe::hal::host::FileTelemetrySink full;
  std::FILE* probe = std::fopen("/dev/full", "wb");
  if (probe == nullptr) return;  // no /dev/full here: nothing more to check
  std::fclose(probe);
  CHECK(full.open("/dev/full", err));
  // Larger than any stream buffer, so the write reaches the device (ENOSPC) now.
  const std::vector<uint8_t> big(1u << 20, 0x55u);
  CHECK(full.send(big.data(), big.size()) == lfe::hal::PortStatus::Error);
  CHECK_EQUAL(1u, full.packets());
}

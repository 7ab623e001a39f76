// Fuzz target: host recorded-telemetry framing (hal/host/recorded_stream.hpp): a file of any
// bytes -> framed packets at the two ports, driven like lfe-sim replay (horizon steps, jumps over
// gaps with nextTime, then everything drained). Properties:
//  R1 every byte is accounted for: bytes_read = file size = bytes_framed + bytes_skipped, and the
//     delivered packets' lengths sum to bytes_framed;
//  R2 every packet is delivered once: packets_read = to_star + to_gps = packets popped, and the
//     stream is exhausted at the end (no packet lost, none invented);
//  R3 each port's packets are pieces of the file, in file order, not overlapping; a GPS-port
//     packet carries the GPS APID, no packet is longer than kMaxPacketBytes, a packet shorter
//     than its length field says is the file's last;
//  R4 the replay loop ends (bounded steps), and sanitizers see no invalid access.
// The input goes to a temporary file per process (RecordedStream reads files only).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "codec/packets.hpp"
#include "fuzz_support.hpp"
#include "host/recorded_stream.hpp"

namespace {

using lfe::hal::host::RecordedStream;

const std::string& tempPath() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    std::string p = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") +
                    "/lfe-fuzz-stream-" + std::to_string(static_cast<long>(getpid())) + ".bin";
    return p;
  }();
  return path;
}

struct Remover {
  ~Remover() { std::remove(tempPath().c_str()); }
} remover;  // the file goes when the process ends normally

struct Port {
  bool gps;
  size_t search_from = 0;  // R3: the next packet of this port lies at or after this offset
  uint64_t packets = 0;
  uint64_t bytes = 0;
};

void drain(RecordedStream& s, Port& port, const std::vector<uint8_t>& file) {
  uint8_t buf[RecordedStream::kMaxPacketBytes];
  for (;;) {
    size_t length = 0;
    const lfe::hal::PortStatus st = port.gps ? s.popGps(buf, sizeof buf, length)
                                             : s.popStar(buf, sizeof buf, length);
    if (st != lfe::hal::PortStatus::Ok) {
      FUZZ_CHECK(st == lfe::hal::PortStatus::Empty);
      return;
    }
    FUZZ_CHECK(length > 0u && length <= RecordedStream::kMaxPacketBytes);
    // R3: a packet cut short (its header, or less than its length field says) is the file's last
    // octets; any other is found at its leftmost occurrence at or after the previous packet's end
    // (greedy is exact for an in-order, non-overlapping embedding).
    const bool cut = length < 6u || length < ((static_cast<size_t>(buf[4]) << 8) | buf[5]) + 7u;
    if (cut) {
      FUZZ_CHECK(length <= file.size() && file.size() - length >= port.search_from);
      FUZZ_CHECK(std::memcmp(file.data() + file.size() - length, buf, length) == 0);
      port.search_from = file.size();
    } else {
      size_t at = port.search_from;
      while (at + length <= file.size() && std::memcmp(file.data() + at, buf, length) != 0) ++at;
      FUZZ_CHECK(at + length <= file.size());
      port.search_from = at + length;
    }
    if (length >= 6u) {
      const uint16_t apid = static_cast<uint16_t>(((buf[0] & 0x07u) << 8) | buf[1]);
      FUZZ_CHECK((apid == lfe::hal::kApidGps) == port.gps);
    } else {
      FUZZ_CHECK(!port.gps);  // a header cut by the end of the file goes to the star port
    }
    ++port.packets;
    port.bytes += length;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> file(data, data + size);
  {
    std::FILE* f = std::fopen(tempPath().c_str(), "wb");
    FUZZ_CHECK(f != nullptr);
    FUZZ_CHECK(size == 0u || std::fwrite(data, 1, size, f) == size);
    FUZZ_CHECK(std::fclose(f) == 0);
  }
  RecordedStream s;
  std::string error;
  FUZZ_CHECK(s.open(tempPath(), error));
  FUZZ_CHECK(s.fileBytes() == size);
  Port star{false};
  Port gps{true};
  double horizon = 0.0;
  if (s.firstTime(horizon)) {
    // The replay's loop (ground/replay: epochs of 0.1 s, jump at a gap), bounded for the fuzzer.
    for (int step = 0; step < 64 && !s.exhausted(); ++step) {
      s.setHorizon(horizon);
      drain(s, star, file);
      drain(s, gps, file);
      double next = 0.0;
      horizon = s.nextTime(next) && next > horizon ? next : horizon + 0.1;
    }
  }
  s.setHorizon(1e300);  // the end of the replay: everything left is delivered
  drain(s, star, file);
  drain(s, gps, file);
  FUZZ_CHECK(s.exhausted());  // R2
  const lfe::hal::host::StreamStats& st = s.stats();
  FUZZ_CHECK(st.bytes_read == size);  // R1
  FUZZ_CHECK(st.bytes_framed + st.bytes_skipped == st.bytes_read);
  FUZZ_CHECK(star.bytes + gps.bytes == st.bytes_framed);
  FUZZ_CHECK(st.packets_read == st.packets_to_star_port + st.packets_to_gps_port);  // R2
  FUZZ_CHECK(star.packets == st.packets_to_star_port && gps.packets == st.packets_to_gps_port);
  FUZZ_CHECK(st.truncated_tail <= 1u);
  return 0;
}

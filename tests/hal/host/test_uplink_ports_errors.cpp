// Host uplink ports (hal/host/uplink_ports): the I/O error paths. The store file is opened,
// sought and closed on every access (uplink_ports.hpp), so a file that disappears, shrinks or
// cannot be created shows as a store error (PortStatus::Error), which the table store turns into
// a corrupt copy or a failed save (docs/design/uplink.md UPL-012/013); a TC stream that is not
// whole CCSDS packets is refused at load with the octet where framing failed.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "codec/telecommands.hpp"
#include "compensator/compensator.hpp"
#include "host/uplink_ports.hpp"
#include "store/table_store.hpp"
#include "support/uplink_fixture.hpp"

#include <CppUTest/TestHarness.h>

using namespace lfe;
using namespace lfe::hal;

namespace {
std::string tmpPath(const char* name) { return std::string("/tmp/lfe-uplink-err-") + name; }
constexpr size_t kFileBytes = NvStorePort::kSlotCount * kStoreSlotBytes;

size_t fileSize(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  return f ? static_cast<size_t>(f.tellg()) : 0u;
}
}  // namespace

TEST_GROUP(FileNvStoreErrors){};

// A missing file is created erased; an empty one too (never written); a path that cannot be
// created is refused with the path in the message.
TEST(FileNvStoreErrors, OpenCreatesOrRefuses) {
  const std::string path = tmpPath("new.bin");
  std::remove(path.c_str());
  host::FileNvStore f;
  std::string err;
  CHECK_TEXT(f.open(path, err), err.c_str());
  LONGS_EQUAL(kFileBytes, fileSize(path));
  uint8_t b[16] = {1};
  CHECK(f.read(1, kStoreSlotBytes - 16u, b, sizeof b) == PortStatus::Ok);
  for (uint8_t v : b) LONGS_EQUAL(0, v);
  { std::ofstream(path, std::ios::trunc); }  // zero octets
  host::FileNvStore g;
  CHECK_TEXT(g.open(path, err), err.c_str());
  LONGS_EQUAL(kFileBytes, fileSize(path));
  std::remove(path.c_str());
  const std::string bad = "/nonexistent-lfe-dir/store.bin";
  host::FileNvStore h;
  CHECK_FALSE(h.open(bad, err));
  CHECK(err.find("cannot create") != std::string::npos);
  CHECK(err.find(bad) != std::string::npos);
}

// Reads and writes outside a slot (slot >= 2, offset or length beyond 1714 octets) are errors
// and touch nothing; at the slot's last octet they succeed.
TEST(FileNvStoreErrors, OutsideTheSlotRefused) {
  const std::string path = tmpPath("bounds.bin");
  std::remove(path.c_str());
  host::FileNvStore f;
  std::string err;
  CHECK_TEXT(f.open(path, err), err.c_str());
  uint8_t b[4] = {0xA5, 0xA5, 0xA5, 0xA5};
  CHECK(f.write(2, 0, b, 1) == PortStatus::Error);
  CHECK(f.read(2, 0, b, 1) == PortStatus::Error);
  CHECK(f.write(0, kStoreSlotBytes + 1u, b, 0) == PortStatus::Error);
  CHECK(f.read(0, kStoreSlotBytes - 3u, b, 4) == PortStatus::Error);
  CHECK(f.write(0, kStoreSlotBytes - 3u, b, 4) == PortStatus::Error);
  CHECK(f.write(0, kStoreSlotBytes - 4u, b, 4) == PortStatus::Ok);
  LONGS_EQUAL(kFileBytes, fileSize(path));  // slot 0's end, not slot 1's start
  uint8_t c[4] = {};
  CHECK(f.read(1, 0, c, 4) == PortStatus::Ok);
  LONGS_EQUAL(0, c[0]);
  CHECK(f.read(0, kStoreSlotBytes - 4u, c, 4) == PortStatus::Ok);
  LONGS_EQUAL(0xA5, c[3]);
  std::remove(path.c_str());
}

// The file removed or cut short after open: reads fail (short read), writes fail (the store is
// not silently recreated); through the table store: restore finds no valid copy, save fails and
// says so.
TEST(FileNvStoreErrors, FileGoneOrShortAfterOpen) {
  const std::string path = tmpPath("gone.bin");
  std::remove(path.c_str());
  host::FileNvStore f;
  std::string err;
  CHECK_TEXT(f.open(path, err), err.c_str());
  {
    TableStore store(f);
    TableService svc;
    const std::vector<uint8_t> img = uplink_test::makeImage(31);
    CHECK(store.save(img.data(), img.size(), 31, svc) == StoreHealth::Ok);  // slot 1
  }
  { std::ofstream cut(path, std::ios::binary | std::ios::trunc); cut.write("LFES", 4); }
  uint8_t b[8];
  CHECK(f.read(0, 0, b, sizeof b) == PortStatus::Error);  // 4 of 8 octets there
  CHECK(f.read(1, 0, b, sizeof b) == PortStatus::Error);  // beyond the end
  {
    TableStore store(f);
    TableService svc;
    Compensator comp;
    CHECK(store.restore(svc, comp) == StoreHealth::NoValidCopy);
    CHECK_FALSE(comp.hasTable());
  }
  std::remove(path.c_str());
  CHECK(f.read(0, 0, b, sizeof b) == PortStatus::Error);
  CHECK(f.write(0, 0, b, sizeof b) == PortStatus::Error);
  std::ifstream none(path);
  CHECK_FALSE(none.good());  // not recreated by the write
  TableStore store(f);
  TableService svc;
  const std::vector<uint8_t> img = uplink_test::makeImage(32);
  CHECK(store.save(img.data(), img.size(), 32, svc) == StoreHealth::WriteFailed);
  CHECK(StoreHealth::WriteFailed == svc.status(Compensator()).store_status);
}

TEST_GROUP(MemoryNvStore){};

// The in-memory store keeps the same slot bounds; fail_writes models a write-protected store.
TEST(MemoryNvStore, BoundsAndWriteFailure) {
  host::MemoryNvStore m;
  uint8_t b[2] = {7, 8};
  CHECK(m.write(2, 0, b, 2) == PortStatus::Error);
  CHECK(m.read(0, kStoreSlotBytes - 1u, b, 2) == PortStatus::Error);
  CHECK(m.write(1, kStoreSlotBytes - 2u, b, 2) == PortStatus::Ok);
  LONGS_EQUAL(7, m.bytes[kFileBytes - 2u]);
  m.fail_writes = true;
  b[0] = 9;
  CHECK(m.write(1, kStoreSlotBytes - 2u, b, 2) == PortStatus::Error);
  uint8_t c[2] = {};
  CHECK(m.read(1, kStoreSlotBytes - 2u, c, 2) == PortStatus::Ok);
  LONGS_EQUAL(7, c[0]);
}

TEST_GROUP(TimedTelecommandPortErrors){};

// A stream whose first octets are not a CCSDS header of version 0, or with garbage after a
// whole packet, is refused with the octet where framing failed.
TEST(TimedTelecommandPortErrors, FramingErrorsNamed) {
  uint8_t b[kMaxTcBytes];
  TableCommand c = uplink_test::simpleCmd(TcCode::Status, 0);
  c.t_s = 1400000000.0;
  const size_t n = encodeTableCommand(c, b, sizeof b);
  std::vector<uint8_t> stream(b, b + n);
  stream.push_back(0xE0u);  // version 7, and only one octet
  host::TimedTelecommandPort port;
  std::string err;
  CHECK_FALSE(port.load(stream, err));
  CHECK(err.find("octet " + std::to_string(n)) != std::string::npos);
  std::vector<uint8_t> empty;
  host::TimedTelecommandPort none;
  CHECK(none.load(empty, err));
  LONGS_EQUAL(0, none.pending());
}

// A packet without a time (no secondary header, or too short for a CUC) is released at once;
// a receive buffer smaller than the packet gets its first octets (the decoder then refuses it).
TEST(TimedTelecommandPortErrors, UntimedPacketsAndShortBuffer) {
  uint8_t b[kMaxTcBytes];
  TableCommand c = uplink_test::simpleCmd(TcCode::Status, 0);
  c.t_s = 1400000000.0;
  const size_t n = encodeTableCommand(c, b, sizeof b);
  host::TimedTelecommandPort port;
  std::vector<uint8_t> untimed(b, b + n);
  untimed[0] = static_cast<uint8_t>(untimed[0] & ~0x08u);  // secondary header flag off
  port.add(untimed.data(), untimed.size());
  port.add(b, 3);  // not even a header
  port.add(b, n);
  port.setHorizon(0.0);
  uint8_t out[kMaxTcBytes];
  size_t len = 0;
  CHECK(port.receive(out, sizeof out, len) == PortStatus::Ok);
  LONGS_EQUAL(n, len);
  CHECK(port.receive(out, sizeof out, len) == PortStatus::Ok);
  LONGS_EQUAL(3, len);
  CHECK(port.receive(out, sizeof out, len) == PortStatus::Empty);  // the timed one waits
  port.setHorizon(1400000000.0);
  CHECK(port.receive(out, 10, len) == PortStatus::Ok);
  LONGS_EQUAL(10, len);
  TableCommand d{};
  CHECK(decodeTableCommand(out, len, d) != Reject::None);
  CHECK(port.receive(out, sizeof out, len) == PortStatus::Empty);
}

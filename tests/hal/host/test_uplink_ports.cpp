// Host uplink ports (hal/host/uplink_ports): the store file with two copies, the timed TC queue.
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
std::string tmpPath(const char* name) { return std::string("/tmp/lfe-uplink-") + name; }
}  // namespace

TEST_GROUP(FileNvStore){};

// UPL-011/012/013 on the host store: a file survives the "restart" (new objects), a flipped octet
// in the newest copy falls back to the other, both flipped gives no table.
TEST(FileNvStore, RestartAndFallbackThroughTheFile) {
  const std::string path = tmpPath("store.bin");
  std::remove(path.c_str());
  std::string err;
  for (uint16_t id = 1; id <= 2; ++id) {
    host::FileNvStore f;
    CHECK_TEXT(f.open(path, err), err.c_str());
    TableStore store(f);
    TableService svc;
    Compensator comp;
    store.restore(svc, comp);
    const std::vector<uint8_t> img = uplink_test::makeImage(id);
    CHECK(store.save(img.data(), img.size(), id, svc) == StoreHealth::Ok);
  }
  auto restore = [&](uint16_t expect_id, StoreHealth expect) {
    host::FileNvStore f;
    CHECK_TEXT(f.open(path, err), err.c_str());
    TableStore store(f);
    TableService svc;
    Compensator comp;
    CHECK(store.restore(svc, comp) == expect);
    LONGS_EQUAL(expect_id, comp.hasTable() ? comp.table().table_id : 0);
  };
  restore(2, StoreHealth::Ok);
  auto flip = [&](size_t at) {
    std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
    f.seekg(static_cast<std::streamoff>(at));
    char c = 0;
    f.get(c);
    f.seekp(static_cast<std::streamoff>(at));
    f.put(static_cast<char>(c ^ 0x04));
  };
  flip(0 * kStoreSlotBytes + 300);  // table 2 went to slot 0 (first save: slot 1)
  restore(1, StoreHealth::OneCopyBad);
  flip(1 * kStoreSlotBytes + 1000);
  restore(0, StoreHealth::NoValidCopy);
  std::remove(path.c_str());
}

TEST(FileNvStore, WrongSizeRefused) {
  const std::string path = tmpPath("short.bin");
  { std::ofstream(path) << "short"; }
  host::FileNvStore f;
  std::string err;
  CHECK_FALSE(f.open(path, err));
  CHECK(err.find(path) != std::string::npos);
  std::remove(path.c_str());
}

TEST_GROUP(TimedTelecommandPort){};

// UPL-016: TCs are released at their CUC time, in stream order.
TEST(TimedTelecommandPort, ReleasedAtTheirTime) {
  std::vector<uint8_t> stream;
  uint8_t b[kMaxTcBytes];
  for (int i = 0; i < 3; ++i) {
    TableCommand c = uplink_test::simpleCmd(TcCode::Status, 0);
    c.t_s = 1400000000.0 + 10.0 * i;
    const size_t n = encodeTableCommand(c, b, sizeof b);
    stream.insert(stream.end(), b, b + n);
  }
  host::TimedTelecommandPort port;
  std::string err;
  CHECK(port.load(stream, err));
  size_t len = 0;
  port.setHorizon(1400000009.9);
  CHECK(port.receive(b, sizeof b, len) == PortStatus::Ok);
  CHECK(port.receive(b, sizeof b, len) == PortStatus::Empty);
  port.setHorizon(1400000020.0);
  CHECK(port.receive(b, sizeof b, len) == PortStatus::Ok);
  CHECK(port.receive(b, sizeof b, len) == PortStatus::Ok);
  LONGS_EQUAL(0, port.pending());
  stream.pop_back();
  host::TimedTelecommandPort cut;
  CHECK_FALSE(cut.load(stream, err));
}

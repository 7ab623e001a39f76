// HEAP-001: the on-board code (fsw + hal: codec, runner, compensator) allocates nothing per cycle.
// This program replaces malloc/free/calloc/realloc and every operator new/delete with counting
// versions, prepares 10,000 cycles of encoded packets (allocation allowed), then runs the cycles
// through the on-board CycleRunner with allocation-free ports and asserts that the counters did
// not move. Prints "1 passed, 0 failed" or "0 passed, 1 failed".
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#include "codec/packets.hpp"
#include "codec/telecommands.hpp"
#include "compensator/compensator.hpp"
#include "core/simple_scenario.hpp"
#include "math/rotation.hpp"
#include "runner/cycle_runner.hpp"
#include "store/table_store.hpp"
#include "uplink/table_service.hpp"

extern "C" void* __libc_malloc(size_t);
extern "C" void __libc_free(void*);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);

namespace {
volatile bool g_counting = false;
volatile unsigned long g_allocs = 0;
volatile unsigned long g_frees = 0;
}  // namespace

extern "C" void* malloc(size_t n) {
  if (g_counting) ++g_allocs;
  return __libc_malloc(n);
}
extern "C" void free(void* p) {
  if (g_counting && p) ++g_frees;
  __libc_free(p);
}
extern "C" void* calloc(size_t a, size_t b) {
  if (g_counting) ++g_allocs;
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_counting) ++g_allocs;
  return __libc_realloc(p, n);
}
void* operator new(size_t n) {
  if (g_counting) ++g_allocs;
  void* p = __libc_malloc(n ? n : 1);
  if (!p) std::abort();
  return p;
}
void* operator new[](size_t n) { return operator new(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  if (g_counting) ++g_allocs;
  return __libc_malloc(n ? n : 1);
}
void* operator new[](size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept {
  if (g_counting && p) ++g_frees;
  __libc_free(p);
}
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete(void* p, size_t) noexcept { operator delete(p); }
void operator delete[](void* p, size_t) noexcept { operator delete(p); }

namespace {

constexpr int kCycles = 10000;

// Ports over packets prepared in advance: no allocation on receive/send.
struct Prepared {
  std::vector<uint8_t> bytes;
  std::vector<size_t> offset, length;
  std::vector<int> cycle;  // packet belongs to this cycle
  size_t next = 0;
  int current = 0;
};

// Serves the prepared packets of the current cycle, allocation-free.
lfe::hal::PortStatus serve(Prepared& p, uint8_t* buf, size_t cap, size_t& len) {
  if (p.next >= p.cycle.size() || p.cycle[p.next] > p.current) return lfe::hal::PortStatus::Empty;
  len = p.length[p.next] < cap ? p.length[p.next] : cap;
  std::memcpy(buf, p.bytes.data() + p.offset[p.next], len);
  ++p.next;
  return lfe::hal::PortStatus::Ok;
}

// One prepared queue behind any input port (the three ports share the receive signature).
class PreparedPort final : public lfe::hal::StarSensorPort,
                           public lfe::hal::GpsPort,
                           public lfe::hal::TelecommandPort {
 public:
  explicit PreparedPort(Prepared& p) : p_(p) {}
  lfe::hal::PortStatus receive(uint8_t* buf, size_t cap, size_t& len) override { return serve(p_, buf, cap, len); }

 private:
  Prepared& p_;
};

class Sink final : public lfe::hal::TelemetrySink {
 public:
  lfe::hal::PortStatus send(const uint8_t* p, size_t n) override {
    bytes += n;
    last = p[n - 1];
    return lfe::hal::PortStatus::Ok;
  }
  unsigned long bytes = 0;
  uint8_t last = 0;
};

// The non-volatile store in static memory.
class Store final : public lfe::hal::NvStorePort {
 public:
  size_t slotBytes() const override { return lfe::hal::kStoreSlotBytes; }
  lfe::hal::PortStatus read(uint8_t s, size_t off, uint8_t* b, size_t n) override {
    if (s >= kSlotCount || off + n > lfe::hal::kStoreSlotBytes) return lfe::hal::PortStatus::Error;
    std::memcpy(b, &bytes_[s][off], n);
    return lfe::hal::PortStatus::Ok;
  }
  lfe::hal::PortStatus write(uint8_t s, size_t off, const uint8_t* d, size_t n) override {
    if (s >= kSlotCount || off + n > lfe::hal::kStoreSlotBytes) return lfe::hal::PortStatus::Error;
    std::memcpy(&bytes_[s][off], d, n);
    return lfe::hal::PortStatus::Ok;
  }

 private:
  uint8_t bytes_[kSlotCount][lfe::hal::kStoreSlotBytes] = {};
};

void add(Prepared& p, const uint8_t* b, size_t n, int cycle) {
  p.offset.push_back(p.bytes.size());
  p.length.push_back(n);
  p.cycle.push_back(cycle);
  p.bytes.insert(p.bytes.end(), b, b + n);
}

}  // namespace

int main() {
  const lfe::sim::SimpleScenario s = lfe::sim::defaultSimpleScenario();
  Prepared star, gps;
  uint8_t buf[256];
  const double period = s.mission.cycle_period_s;
  for (int i = 0; i < kCycles; ++i) {
    const double t = s.t_start_s + i * period;
    const lfe::sim::OrbitState o = lfe::sim::orbitAt(s, t);
    for (int h = 0; h < 3; ++h) {
      lfe::Quat q = (lfe::sim::bodyAttitude(o) * lfe::sim::headInstallationTrue(s, h, o.u_rad)).normalized();
      lfe::StarSample ss{static_cast<lfe::Head>(h), static_cast<uint16_t>(i & 0x3FFF), t, lfe::math::toWire(q),
                         lfe::star_status::kAttitudeValid, 10};
      add(star, buf, lfe::hal::encodeStarSample(ss, buf, sizeof buf), i);
    }
    if (i % 10 == 0) {
      lfe::GpsFix g{};
      g.t_s = t;
      for (int k = 0; k < 3; ++k) {
        g.r_ecef_m[k] = o.r_ecef_m[k];
        g.v_ecef_m_s[k] = o.v_ecef_m_s[k];
      }
      g.status = lfe::gps_status::kFixValid;
      add(gps, buf, lfe::hal::encodeGpsFix(g, buf, sizeof buf), i);
    }
  }
  uint8_t img[lfe::kMaxTableImageSize];
  const size_t len = lfe::encodeTable(lfe::sim::trueTable(s, 7), img, sizeof img);

  // The uplink path (HEAP-001 with UPL-015): table 8 loaded in 300-octet segments at cycle 2000,
  // validated, activated at the epoch of cycle 5000, dumped and reported at 6000.
  uint8_t img8[lfe::kMaxTableImageSize];
  const size_t len8 = lfe::encodeTable(lfe::sim::trueTable(s, 8), img8, sizeof img8);
  Prepared tcs;
  uint8_t tcbuf[lfe::hal::kMaxTcBytes];
  uint16_t tc_seq = 0;
  auto addTc = [&](lfe::TableCommand c, int cycle) {
    c.seq_count = tc_seq++;
    c.t_s = s.t_start_s + cycle * period;
    add(tcs, tcbuf, lfe::hal::encodeTableCommand(c, tcbuf, sizeof tcbuf), cycle);
  };
  for (size_t off = 0; off < len8; off += 300) {
    lfe::TableCommand c{};
    c.code = lfe::TcCode::Load;
    c.table_id = 8;
    c.image_length = static_cast<uint16_t>(len8);
    c.offset = static_cast<uint16_t>(off);
    c.length = static_cast<uint16_t>(len8 - off < 300 ? len8 - off : 300);
    c.data = img8 + off;
    addTc(c, 2000);
  }
  lfe::TableCommand v{};
  v.code = lfe::TcCode::Validate;
  v.table_id = 8;
  addTc(v, 2001);
  lfe::TableCommand a = v;
  a.code = lfe::TcCode::Activate;
  a.activation = lfe::ActivationMode::AtTime;
  a.activate_at_gps_s = s.t_start_s + 5000 * period;
  addTc(a, 2002);
  lfe::TableCommand d{};
  d.code = lfe::TcCode::Dump;
  d.dump_which = lfe::DumpWhich::Active;
  d.dump_segment_bytes = 512;
  addTc(d, 6000);
  lfe::TableCommand st{};
  st.code = lfe::TcCode::Status;
  addTc(st, 6000);

  static lfe::Compensator comp;
  static lfe::TableService service;
  static Store nv;
  static lfe::hal::TableStore store(nv);
  PreparedPort tp(tcs);
  PreparedPort sp(star);
  PreparedPort gp(gps);
  Sink sink;
  static lfe::hal::CycleRunner runner(comp, static_cast<lfe::hal::StarSensorPort&>(sp),
                                          static_cast<lfe::hal::GpsPort&>(gp), sink, 10);
  if (comp.configure(s.mission.compensator) != lfe::ConfigStatus::Ok ||
      comp.installTable(img, len) != lfe::TableStatus::Ok) {
    std::printf("heap_test: setup failed\n0 passed, 1 failed\n");
    return 1;
  }
  runner.attachTableService(service, static_cast<lfe::hal::TelecommandPort&>(tp), &store);
  lfe::CycleOutput out{};
  unsigned corrected = 0;
  g_counting = true;
  (void)store.restore(service, comp);  // empty store: keeps the installed table
  for (int i = 0; i < kCycles; ++i) {
    star.current = gps.current = tcs.current = i;
    runner.runCycle(s.t_start_s + i * period, out);
    corrected += (out.flags & lfe::out_flags::kExternalCorrected) != 0;
  }
  g_counting = false;
  const unsigned long allocs = g_allocs, frees = g_frees;
  const lfe::TableServiceStatus ss = service.status(comp);
  std::printf("heap_test: %d cycles, %u corrected, %lu TM bytes, %u TC accepted, %u rejected, active table %u, "
              "store sequence %u, allocations %lu, frees %lu\n", kCycles, corrected, sink.bytes,
              ss.tc_accepted, ss.tc_rejected, ss.active_table_id, store.sequence(), allocs, frees);
  // The loop must really have run the on-board path (not an empty loop that trivially allocates nothing).
  const bool ok = allocs == 0 && frees == 0 && corrected > kCycles - 10 && sink.bytes > 0 &&
                  ss.active_table_id == 8 && ss.tc_rejected == 0 && ss.tc_accepted == tcs.cycle.size() &&
                  store.sequence() == 1;
  std::printf(ok ? "1 passed, 0 failed\n" : "0 passed, 1 failed\n");
  return ok ? 0 : 1;
}

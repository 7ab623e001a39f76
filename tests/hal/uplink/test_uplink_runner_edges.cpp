// CycleRunner's telecommand path at its edges (hal/runner, docs/design/uplink.md): a TC port
// error, more TCs than one cycle handles, packets too short for a header or a command code, a
// board without a store, a dump segment above the TM's bound. In-memory ports only.
#include <cstdint>
#include <cstring>
#include <vector>

#include "codec/packets.hpp"
#include "codec/telecommands.hpp"
#include "compensator/compensator.hpp"
#include "runner/cycle_runner.hpp"
#include "runner_ports.hpp"
#include "support/uplink_fixture.hpp"

#include <CppUTest/TestHarness.h>

using namespace lfe;
using namespace lfe::hal;
using namespace uplink_test;

namespace {
constexpr double kT = 1400001000.0;

struct Board {
  Compensator comp;
  TableService svc;
  Queue tc, star, gps;
  Sink sink;
  CycleRunner runner;
  uint16_t seq = 0;
  double t = kT;
  Board() : runner(comp, star, gps, sink, 0) { runner.attachTableService(svc, tc, nullptr); }
  void command(TableCommand c) {
    c.seq_count = seq++;
    c.t_s = t;
    Packet p(kMaxTcBytes);
    p.resize(encodeTableCommand(c, p.data(), p.size()));
    CHECK(!p.empty());
    tc.q.push_back(p);
  }
  void cycle() {
    CycleOutput out{};
    runner.runCycle(t, out);
    t += 0.1;
  }
  int runUntilIdle(int max_cycles = 3000) {
    int n = 0;
    while (n < max_cycles && (tc.next < tc.q.size() || svc.tcInProgress() || svc.status(comp).activation_pending)) {
      cycle();
      ++n;
    }
    CHECK(n < max_cycles);
    return n;
  }
};
}  // namespace

TEST_GROUP(UplinkRunnerEdges){};

// A TC port error ends that cycle's draining (counted); the queued TCs come the next cycle.
TEST(UplinkRunnerEdges, PortErrorCountedAndRetriedNextCycle) {
  Board b;
  b.command(simpleCmd(TcCode::Status, 0));
  b.tc.errors_before = 1;
  b.cycle();
  LONGS_EQUAL(1, b.runner.counters().port_errors);
  LONGS_EQUAL(0, b.runner.counters().tc_received);
  b.cycle();
  LONGS_EQUAL(1, b.runner.counters().tc_received);
  LONGS_EQUAL(1, b.sink.acks().size());
}

// At most kMaxTcPerCycle (one) TC per cycle; the rest wait in the port's queue and come one per
// cycle, in order, each acknowledged once.
TEST(UplinkRunnerEdges, TelecommandsBeyondTheCycleBoundWait) {
  Board b;
  const int n = 5;
  for (int i = 0; i < n; ++i) b.command(simpleCmd(TcCode::Status, 0));
  b.cycle();
  LONGS_EQUAL(CycleRunner::kMaxTcPerCycle, b.runner.counters().tc_received);
  LONGS_EQUAL(1, b.sink.acks().size());
  LONGS_EQUAL(n - 1, b.runUntilIdle());
  const std::vector<AckTm> acks = b.sink.acks();
  LONGS_EQUAL(n, acks.size());
  for (int i = 0; i < n; ++i) LONGS_EQUAL(i, acks[static_cast<size_t>(i)].tc_seq_count);
}

// ICD acknowledgement: sequence count 0 if the header is unreadable, command code 0 if the
// packet is shorter than 14 octets; reason invalid_packet with the decoder's reason as detail.
TEST(UplinkRunnerEdges, ShortPacketsAcknowledgedWithZeros) {
  Board b;
  b.command(simpleCmd(TcCode::Status, 0));
  b.command(simpleCmd(TcCode::Status, 0));
  b.tc.q[0].resize(3);   // not a header
  b.tc.q[1].resize(13);  // header and CUC, no code
  b.runUntilIdle();
  const std::vector<AckTm> acks = b.sink.acks();
  LONGS_EQUAL(2, acks.size());
  LONGS_EQUAL(0, acks[0].tc_seq_count);
  LONGS_EQUAL(0, acks[0].command);
  LONGS_EQUAL(static_cast<int>(AckReason::InvalidPacket), acks[0].reason);
  CHECK(acks[0].detail != 0u);
  LONGS_EQUAL(1, acks[1].tc_seq_count);  // the header is readable
  LONGS_EQUAL(0, acks[1].command);
  LONGS_EQUAL(static_cast<int>(AckReason::InvalidPacket), acks[1].reason);
  LONGS_EQUAL(2, b.svc.status(b.comp).tc_rejected);
}

// Without a store the activation still happens (nothing saved); a dump segment above 128 octets
// is sent in segments of 128 (TableService::kMaxDumpSegmentBytes: one per cycle).
TEST(UplinkRunnerEdges, NoStoreAndDumpSegmentCapped) {
  Board b;
  const Packet img = makeImage(51);
  CHECK(img.size() > 999u);
  for (size_t off = 0; off < img.size(); off += 999) {
    b.command(loadCmd(51, img, off, img.size() - off < 999 ? img.size() - off : 999));
  }
  b.command(simpleCmd(TcCode::Validate, 51));
  b.command(simpleCmd(TcCode::Activate, 51));
  b.runUntilIdle();
  CHECK(b.comp.hasTable());
  LONGS_EQUAL(51, b.comp.table().table_id);
  TableCommand d = simpleCmd(TcCode::Dump, 0);
  d.dump_which = DumpWhich::Active;
  d.dump_segment_bytes = 1500;
  b.command(d);
  b.runUntilIdle();
  const std::vector<DumpTm> dumps = b.sink.dumps();
  const size_t seg = TableService::kMaxDumpSegmentBytes;
  LONGS_EQUAL((img.size() + seg - 1) / seg, dumps.size());
  for (size_t i = 0; i < dumps.size(); ++i) {
    LONGS_EQUAL(i * seg, dumps[i].offset);
    LONGS_EQUAL(i + 1 < dumps.size() ? seg : img.size() - i * seg, dumps[i].length);
    CHECK(std::memcmp(dumps[i].data, img.data() + i * seg, dumps[i].length) == 0);
  }
  LONGS_EQUAL(1, b.sink.acks().size() - 4u);  // the DUMP's one ack (after 2 LOADs, VALIDATE, ACTIVATE)
}

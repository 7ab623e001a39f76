// The uplink through the HAL: TC/TM codec, CycleRunner with a table service, the two-copy store.
// Requirement IDs: docs/design/uplink.md (UPL-xxx). In-memory ports only, so this runner also
// runs on the flight targets.
#include <cstdint>
#include <cstring>
#include <vector>

#include "codec/crc16.hpp"
#include "codec/packets.hpp"
#include "codec/space_packet.hpp"
#include "codec/telecommands.hpp"
#include "compensator/compensator.hpp"
#include "runner/cycle_runner.hpp"
#include "store/table_store.hpp"
#include "runner_ports.hpp"
#include "support/uplink_fixture.hpp"

#include <CppUTest/TestHarness.h>

using namespace lfe;
using namespace lfe::hal;
using namespace uplink_test;

namespace {
constexpr double kT = 1400001000.0;

struct MemStore final : public NvStorePort {
  uint8_t bytes[kSlotCount][kStoreSlotBytes] = {};
  bool fail = false;
  size_t slotBytes() const override { return kStoreSlotBytes; }
  PortStatus read(uint8_t s, size_t off, uint8_t* b, size_t n) override {
    if (s >= kSlotCount || off + n > kStoreSlotBytes) return PortStatus::Error;
    std::memcpy(b, &bytes[s][off], n);
    return PortStatus::Ok;
  }
  PortStatus write(uint8_t s, size_t off, const uint8_t* d, size_t n) override {
    if (fail || s >= kSlotCount || off + n > kStoreSlotBytes) return PortStatus::Error;
    std::memcpy(&bytes[s][off], d, n);
    return PortStatus::Ok;
  }
};

Packet encodeTc(const TableCommand& c) {
  Packet p(kMaxTcBytes);
  p.resize(encodeTableCommand(c, p.data(), p.size()));
  CHECK(!p.empty());
  return p;
}

// A board: compensator, service, store, runner with in-memory ports.
struct Board {
  Compensator comp;
  TableService svc;
  Queue tc, star, gps;
  Sink sink;
  TableStore store;
  CycleRunner runner;
  uint16_t seq = 0;
  double t = kT;
  explicit Board(MemStore& nv) : store(nv), runner(comp, star, gps, sink, 0) {
    runner.attachTableService(svc, tc, &store);
  }
  void command(TableCommand c) {
    c.seq_count = seq++;
    c.t_s = t;
    tc.q.push_back(encodeTc(c));
  }
  CycleOutput cycle() {
    CycleOutput out{};
    runner.runCycle(t, out);
    t += 0.1;
    return out;
  }
  // Cycles until every queued TC is acknowledged and no activation is pending (TCs take several
  // cycles each: docs/icd/telecommands.md "Latency"). Returns the cycles run.
  int runUntilIdle(int max_cycles = 3000) {
    int n = 0;
    while (n < max_cycles && (tc.next < tc.q.size() || svc.tcInProgress() || svc.status(comp).activation_pending)) {
      cycle();
      ++n;
    }
    CHECK(n < max_cycles);
    return n;
  }
  void upload(const Packet& img, uint16_t id, size_t seg) {
    for (size_t off = 0; off < img.size(); off += seg) {
      command(loadCmd(id, img, off, img.size() - off < seg ? img.size() - off : seg));
    }
    TableCommand v = simpleCmd(TcCode::Validate, id);
    command(v);
    command(simpleCmd(TcCode::Activate, id));
  }
  // Upload, validate and activate table id (until switched).
  void install(uint16_t id) {
    upload(makeImage(id), id, 999);
    runUntilIdle();
  }
};

std::vector<TableCommand> everyCommand(const Packet& img) {
  std::vector<TableCommand> cmds;
  cmds.push_back(loadCmd(21, img, 128, 64));
  cmds.push_back(simpleCmd(TcCode::Validate, 21));
  TableCommand a = simpleCmd(TcCode::Activate, 21);
  a.activation = ActivationMode::AtTime;
  a.activate_at_gps_s = 1400003600.5;
  cmds.push_back(a);
  cmds.push_back(simpleCmd(TcCode::Abort, 21));
  TableCommand d = simpleCmd(TcCode::Dump, 0);
  d.dump_which = DumpWhich::Inactive;
  d.dump_segment_bytes = 512;
  cmds.push_back(d);
  cmds.push_back(simpleCmd(TcCode::Status, 0));
  for (size_t i = 0; i < cmds.size(); ++i) {
    cmds[i].seq_count = static_cast<uint16_t>(100 + i);
    cmds[i].t_s = 1400000000.0 + static_cast<double>(i);
  }
  return cmds;
}
}  // namespace

TEST_GROUP(TcCodec){};

// UPL-001: every command round-trips through the one codec; lengths as the ICD says.
TEST(TcCodec, RoundTripEveryCommand) {
  const Packet img = makeImage(21);
  const size_t sizes[] = {25 + 64, kValidateTcBytes, kActivateTcBytes, kAbortTcBytes, kDumpTcBytes,
                          kStatusTcBytes};
  const std::vector<TableCommand> cmds = everyCommand(img);
  for (size_t i = 0; i < cmds.size(); ++i) {
    const Packet p = encodeTc(cmds[i]);
    LONGS_EQUAL(sizes[i], p.size());
    PacketInfo info{};
    CHECK(peekPacket(p.data(), p.size(), info));
    CHECK(info.telecommand);
    LONGS_EQUAL(kApidTableTc, info.apid);
    TableCommand c{};
    CHECK(decodeTableCommand(p.data(), p.size(), c) == Reject::None);
    CHECK(c.code == cmds[i].code);
    LONGS_EQUAL(cmds[i].seq_count, c.seq_count);
    CHECK(c.t_s == cmds[i].t_s);
    if (c.code == TcCode::Load) {
      LONGS_EQUAL(128, c.offset);
      LONGS_EQUAL(64, c.length);
      LONGS_EQUAL(img.size(), c.image_length);
      CHECK(std::memcmp(c.data, img.data() + 128, 64) == 0);
    }
    if (c.code == TcCode::Activate) CHECK(c.activate_at_gps_s == 1400003600.5);
    if (c.code == TcCode::Dump) LONGS_EQUAL(512, c.dump_segment_bytes);
  }
  TableCommand too_long = loadCmd(21, img, 0, kMaxLoadSegmentBytes + 1);
  uint8_t buf[kMaxTcBytes + 8];
  LONGS_EQUAL(0, encodeTableCommand(too_long, buf, sizeof buf));
  LONGS_EQUAL(kMaxTcBytes, encodeTableCommand(loadCmd(21, img, 0, kMaxLoadSegmentBytes), buf, sizeof buf));
}

// UPL-002: every single-bit corruption of every telecommand is rejected by the TC decoder.
TEST(TcCodec, EverySingleBitCorruptionRejected) {
  const Packet img = makeImage(21);
  std::vector<TableCommand> cmds = everyCommand(img);
  cmds.push_back(loadCmd(21, img, 0, kMaxLoadSegmentBytes));  // the longest packet too
  long flips = 0;
  for (const TableCommand& cmd : cmds) {
    const Packet p = encodeTc(cmd);
    for (size_t bit = 0; bit < p.size() * 8; ++bit) {
      Packet bad = p;
      bad[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
      TableCommand c{};
      CHECK(decodeTableCommand(bad.data(), bad.size(), c) != Reject::None);
      ++flips;
    }
    TableCommand c{};
    CHECK(decodeTableCommand(p.data(), p.size() - 1, c) == Reject::Truncated);
  }
  CHECK(flips > 9000);
}

// The TM of the service round-trips; the ICD's TM checks (reserved octets) hold.
TEST(TcCodec, ServiceTmRoundTrip) {
  uint8_t b[kMaxDumpTmBytes];
  const AckTm a{5, 1400000000.5, 77, 1, 6, 0};
  LONGS_EQUAL(kAckTmBytes, encodeAckTm(a, b, sizeof b));
  AckTm a2{};
  CHECK(decodeAckTm(b, kAckTmBytes, a2) == Reject::None);
  LONGS_EQUAL(77, a2.tc_seq_count);
  LONGS_EQUAL(6, a2.reason);
  b[3] ^= 1u;
  CHECK(decodeAckTm(b, kAckTmBytes, a2) == Reject::BadCrc);
  const uint8_t data[3] = {1, 2, 3};
  const DumpTm d{1, 1400000000.0, 1, 9, 428, 425, 3, data};
  LONGS_EQUAL(28, encodeDumpTm(d, b, sizeof b));
  DumpTm d2{};
  CHECK(decodeDumpTm(b, 28, d2) == Reject::None);
  LONGS_EQUAL(425, d2.offset);
  LONGS_EQUAL(3, d2.data[2]);
}

TEST_GROUP(UplinkRunner) {
  MemStore nv;
};

// UPL-001, UPL-006, UPL-019: a full lifecycle through packets: one TC taken per cycle and only
// after the previous one completed, each acknowledged once, when its work completes, in order; the
// switch atomic at a cycle boundary (every step before it without a table, every step from it on
// with the new one); events in the TM. Expected cycles (from the slice sizes, independently): the
// TC taken in cycle s_i completes S_i slices later; LOAD of 300 octets S = 5 into an empty buffer,
// 5 + 5 (compare, copy) after; the last 296: 5 + 5; VALIDATE 1 + 24 + 1 + 21 + 1 + 27 = 75; ACTIVATE
// 24 + 27 = 51; then one verification pass (51) and the switch at the next boundary.
TEST(UplinkRunner, FullLifecycleThroughPackets) {
  Board b(nv);
  CHECK(b.store.restore(b.svc, b.comp) == StoreHealth::Empty);
  const Packet img = makeImage(31);
  LONGS_EQUAL(1496, img.size());
  b.upload(img, 31, 300);
  const size_t n_tc = b.tc.q.size();
  LONGS_EQUAL(7, n_tc);
  const int slices[7] = {5, 10, 10, 10, 10, 75, 51};
  std::vector<int> ack_cycle;
  int expected_ack[7];
  int start = 0;
  for (int i = 0; i < 7; ++i) {
    expected_ack[i] = start + slices[i];
    start = expected_ack[i] + 1;
  }
  const int expected_switch = expected_ack[6] + 51 + 1;
  int switch_cycle = -1;
  for (int c = 0; c < 400; ++c) {
    const size_t acks_before = b.sink.acks().size();
    const size_t received_before = b.runner.counters().tc_received;
    const CycleOutput out = b.cycle();
    CHECK(b.runner.counters().tc_received - received_before <= 1u);  // at most one TC taken
    for (size_t k = acks_before; k < b.sink.acks().size(); ++k) ack_cycle.push_back(c);
    const bool has = (out.flags & out_flags::kNoTable) == 0u;  // (table_id needs a phase: no GPS here)
    if (has && switch_cycle < 0) switch_cycle = c;
    if (switch_cycle >= 0) CHECK(has);
  }
  LONGS_EQUAL(n_tc, ack_cycle.size());
  for (int i = 0; i < 7; ++i) LONGS_EQUAL(expected_ack[i], ack_cycle[static_cast<size_t>(i)]);
  LONGS_EQUAL(expected_switch, switch_cycle);
  LONGS_EQUAL(31, b.comp.table().table_id);
  const std::vector<AckTm> acks = b.sink.acks();
  for (size_t i = 0; i < acks.size(); ++i) {
    LONGS_EQUAL(0, acks[i].reason);
    LONGS_EQUAL(i, acks[i].tc_seq_count);
  }
  LONGS_EQUAL(1, b.sink.count(TableEventId::Loaded));
  LONGS_EQUAL(1, b.sink.count(TableEventId::ValidatedOk));
  LONGS_EQUAL(1, b.sink.count(TableEventId::Activated));
  for (const Packet& p : b.sink.tm) {  // the activated event carries the switch cycle's epoch
    EventTm e{};
    if (decodeEventTm(p.data(), p.size(), e) == Reject::None && e.event.id == TableEventId::Activated) {
      DOUBLES_EQUAL(kT + 0.1 * switch_cycle, e.t_s, 1e-3);  // t accumulates 0.1 s steps
    }
  }
  LONGS_EQUAL(n_tc, b.runner.counters().tc_received);
}

// UPL-001/002: a corrupt or unknown TC is acknowledged as rejected with its reason.
TEST(UplinkRunner, BadTelecommandsAcknowledgedRejected) {
  Board b(nv);
  b.command(simpleCmd(TcCode::Status, 0));
  b.tc.q.back()[8] ^= 0x04u;  // CRC no longer matches
  b.command(simpleCmd(TcCode::Status, 0));
  b.tc.q.back()[tc_offset::kCode] = 99;  // unknown code with a good CRC
  Packet& p = b.tc.q.back();
  putU16(p.data() + p.size() - 2, crc16Ccitt(p.data(), p.size() - 2));
  b.command(simpleCmd(TcCode::Validate, 1));
  b.cycle();
  LONGS_EQUAL(1, b.sink.acks().size());  // one TC per cycle
  b.cycle();
  b.cycle();
  const std::vector<AckTm> acks = b.sink.acks();
  LONGS_EQUAL(3, acks.size());
  LONGS_EQUAL(static_cast<int>(AckReason::InvalidPacket), acks[0].reason);
  LONGS_EQUAL(static_cast<int>(Reject::BadCrc), acks[0].detail);
  LONGS_EQUAL(static_cast<int>(AckReason::UnknownCommand), acks[1].reason);
  LONGS_EQUAL(static_cast<int>(AckReason::BufferEmpty), acks[2].reason);
  LONGS_EQUAL(3, b.svc.status(b.comp).tc_rejected);
}

// UPL-010: dump of the inactive and of the active table; the reassembled dump equals the
// uploaded octets and reloads, validates and activates again.
TEST(UplinkRunner, DumpAndReloadEqualsOriginal) {
  Board b(nv);
  const Packet img = makeImage(41, 5, 0x7Bu);
  for (size_t off = 0; off < img.size(); off += 500) {
    b.command(loadCmd(41, img, off, img.size() - off < 500 ? img.size() - off : 500));
  }
  TableCommand d = simpleCmd(TcCode::Dump, 0);
  d.dump_which = DumpWhich::Inactive;
  d.dump_segment_bytes = 200;
  b.command(d);
  b.command(simpleCmd(TcCode::Validate, 41));
  b.command(simpleCmd(TcCode::Activate, 41));
  b.runUntilIdle();
  LONGS_EQUAL(41, b.comp.table().table_id);
  d.dump_which = DumpWhich::Active;
  b.command(d);
  b.runUntilIdle();
  Packet inactive(img.size(), 0), active(img.size(), 0);
  int segs[2] = {0, 0};
  for (const Packet& p : b.sink.tm) {
    DumpTm t{};
    if (decodeDumpTm(p.data(), p.size(), t) != Reject::None) continue;
    LONGS_EQUAL(img.size(), t.image_length);
    LONGS_EQUAL(41, t.table_id);
    Packet& dst = t.which == 0 ? active : inactive;
    std::memcpy(dst.data() + t.offset, t.data, t.length);
    ++segs[t.which];
  }
  const int expect = static_cast<int>((img.size() + 127) / 128);  // 200 asked, capped at 128
  LONGS_EQUAL(expect, segs[0]);
  LONGS_EQUAL(expect, segs[1]);
  CHECK(inactive == img);
  CHECK(active == img);
  // Reload the dump as a new upload (same id: the image carries it).
  MemStore nv2;
  Board c(nv2);
  c.upload(active, 41, 999);
  c.runUntilIdle();
  LONGS_EQUAL(41, c.comp.table().table_id);
  for (const AckTm& a : c.sink.acks()) LONGS_EQUAL(0, a.reason);
}

// UPL-011: the activated table is saved; a restart restores it (and the newest of two).
TEST(UplinkRunner, RestartRestoresActiveTable) {
  {
    Board b(nv);
    b.store.restore(b.svc, b.comp);
    b.install(51);
    b.install(52);
    LONGS_EQUAL(52, b.comp.table().table_id);
    LONGS_EQUAL(2, b.store.sequence());
  }
  Board r(nv);  // restart
  CHECK(r.store.restore(r.svc, r.comp) == StoreHealth::Ok);
  LONGS_EQUAL(52, r.comp.table().table_id);
  const CycleOutput out = r.cycle();
  CHECK((out.flags & out_flags::kNoTable) == 0u);
  LONGS_EQUAL(1, r.sink.count(TableEventId::StoreRestored));
  LONGS_EQUAL(0, r.sink.count(TableEventId::StoreCorrupt));
}

// UPL-012/013: one corrupt copy -> the other; both corrupt -> no correction, flagged.
TEST(UplinkRunner, CorruptStoreFallsBack) {
  {
    Board b(nv);
    b.store.restore(b.svc, b.comp);
    b.install(61);
    b.install(62);
  }
  // Table 62 (sequence 2) is in slot 0 (the first save went to slot 1): corrupt it.
  nv.bytes[0][kStoreHeaderBytes + 100] ^= 0x01u;
  {
    Board r(nv);
    CHECK(r.store.restore(r.svc, r.comp) == StoreHealth::OneCopyBad);
    LONGS_EQUAL(61, r.comp.table().table_id);
    r.cycle();
    LONGS_EQUAL(1, r.sink.count(TableEventId::StoreCorrupt));
    LONGS_EQUAL(1, r.sink.count(TableEventId::StoreRestored));
    CHECK(StoreHealth::OneCopyBad == r.svc.status(r.comp).store_status);
  }
  nv.bytes[1][5] ^= 0x80u;  // the sequence number of the other copy
  Board z(nv);
  CHECK(z.store.restore(z.svc, z.comp) == StoreHealth::NoValidCopy);
  CHECK_FALSE(z.comp.hasTable());
  const CycleOutput out = z.cycle();
  CHECK((out.flags & out_flags::kNoTable) != 0u);
  LONGS_EQUAL(0, out.table_id);
  LONGS_EQUAL(1, z.sink.count(TableEventId::StoreCorrupt));
  LONGS_EQUAL(2, z.sink.events()[0].detail);  // 2 = no valid copy
  // The board still takes a new upload, and saves it over the corrupt copies.
  z.install(63);
  LONGS_EQUAL(63, z.comp.table().table_id);
  Board again(nv);
  CHECK(again.store.restore(again.svc, again.comp) == StoreHealth::OneCopyBad);
  LONGS_EQUAL(63, again.comp.table().table_id);
}

// UPL-011: an interrupted save (power lost after the image, before the header) keeps the old copy.
TEST(UplinkRunner, FailedSaveKeepsPreviousCopy) {
  Board b(nv);
  b.store.restore(b.svc, b.comp);
  b.install(71);
  nv.fail = true;
  b.install(72);
  LONGS_EQUAL(72, b.comp.table().table_id);  // active in RAM
  LONGS_EQUAL(1, b.sink.count(TableEventId::StoreWriteFailed));
  CHECK(StoreHealth::WriteFailed == b.svc.status(b.comp).store_status);
  nv.fail = false;
  Board r(nv);
  r.store.restore(r.svc, r.comp);
  LONGS_EQUAL(71, r.comp.table().table_id);
}

// UPL-014: the status report answers a STATUS TC.
TEST(UplinkRunner, StatusReport) {
  Board b(nv);
  const Packet img = makeImage(81);
  b.command(loadCmd(81, img, 0, 100));
  b.command(simpleCmd(TcCode::Status, 0));
  b.runUntilIdle();
  int found = 0;
  for (const Packet& p : b.sink.tm) {
    StatusTm s{};
    if (decodeStatusTm(p.data(), p.size(), s) != Reject::None) continue;
    ++found;
    CHECK(s.status.buffer_state == BufferState::Loading);
    LONGS_EQUAL(81, s.status.inactive_table_id);
    LONGS_EQUAL(img.size(), s.status.inactive_image_length);
    LONGS_EQUAL(100, s.status.inactive_bytes_loaded);
    CHECK_FALSE(s.status.has_active);
    LONGS_EQUAL(2, s.status.tc_accepted);  // the LOAD and this STATUS
  }
  LONGS_EQUAL(1, found);
}

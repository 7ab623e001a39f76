// The table-service TC/TM codec's refusals, one malformed field at a time, each behind a good
// CRC so that the check named in docs/icd/telecommands.md ("Decoder check order") is the one
// that answers. Requirement IDs: docs/design/uplink.md (UPL-001, UPL-002).
#include <cstdint>
#include <vector>

#include "codec/crc16.hpp"
#include "codec/packets.hpp"
#include "codec/telecommands.hpp"
#include "support/uplink_fixture.hpp"

#include <CppUTest/TestHarness.h>

using namespace lfe;
using namespace lfe::hal;
using namespace uplink_test;

namespace {
using Packet = std::vector<uint8_t>;

Packet encode(const TableCommand& c) {
  Packet p(kMaxTcBytes);
  p.resize(encodeTableCommand(c, p.data(), p.size()));
  CHECK(!p.empty());
  return p;
}

// Rewrites the length field for the packet's (possibly changed) size and recomputes its CRC.
void reframe(Packet& p) {
  const size_t field = p.size() - 7u;
  p[4] = static_cast<uint8_t>(field >> 8);
  p[5] = static_cast<uint8_t>(field & 0xFFu);
  const uint16_t crc = crc16Ccitt(p.data(), p.size() - 2u);
  p[p.size() - 2u] = static_cast<uint8_t>(crc >> 8);
  p[p.size() - 1u] = static_cast<uint8_t>(crc & 0xFFu);
}

// The packet with one more (or one fewer) argument octet, framed and CRC'd as a valid TC.
Packet resized(Packet p, long delta) {
  const uint8_t c0 = p[p.size() - 2u], c1 = p[p.size() - 1u];
  p.resize(p.size() - 2u);
  if (delta > 0) p.insert(p.end(), static_cast<size_t>(delta), 0u);
  else p.resize(p.size() - static_cast<size_t>(-delta));
  p.push_back(c0);
  p.push_back(c1);
  reframe(p);
  return p;
}

Reject decode(const Packet& p) {
  TableCommand c{};
  return decodeTableCommand(p.data(), p.size(), c);
}

TableCommand activateCmd() {
  TableCommand a = simpleCmd(TcCode::Activate, 7);
  a.activation = ActivationMode::AtTime;
  a.activate_at_gps_s = 1400003600.0;
  a.t_s = 1400000000.0;
  return a;
}

TableCommand dumpCmd() {
  TableCommand d = simpleCmd(TcCode::Dump, 0);
  d.dump_which = DumpWhich::Inactive;
  d.dump_segment_bytes = 512;
  d.t_s = 1400000000.0;
  return d;
}
}  // namespace

TEST_GROUP(TcCodecRejects){};

// Spare octet 14 not 0 -> reserved_bits, for every code (checked before the length).
TEST(TcCodecRejects, SpareOctetAfterCodeIsReservedBits) {
  const Packet img = makeImage(7, 1, 0x01u);
  const TableCommand cmds[] = {loadCmd(7, img, 0, 16), simpleCmd(TcCode::Validate, 7), activateCmd(),
                               simpleCmd(TcCode::Abort, 7), dumpCmd(), simpleCmd(TcCode::Status, 0)};
  for (const TableCommand& c : cmds) {
    Packet p = encode(c);
    LONGS_EQUAL(static_cast<int>(Reject::None), static_cast<int>(decode(p)));
    p[14] = 0x01u;
    reframe(p);
    LONGS_EQUAL(static_cast<int>(Reject::ReservedBits), static_cast<int>(decode(p)));
  }
}

// A total that is not the code's -> length_mismatch: one octet more or one fewer (fewer than the
// code's fixed part as well as more than it), for each fixed-size code; LOAD: 25 + its length.
TEST(TcCodecRejects, TotalNotTheCodesIsLengthMismatch) {
  const TableCommand fixed[] = {simpleCmd(TcCode::Validate, 7), activateCmd(), simpleCmd(TcCode::Abort, 7),
                                dumpCmd(), simpleCmd(TcCode::Status, 0)};
  for (const TableCommand& c : fixed) {
    const Packet p = encode(c);
    LONGS_EQUAL(static_cast<int>(Reject::LengthMismatch), static_cast<int>(decode(resized(p, +1))));
    if (p.size() > kStatusTcBytes) {  // STATUS is the minimum: one fewer is a frame error
      LONGS_EQUAL(static_cast<int>(Reject::LengthMismatch), static_cast<int>(decode(resized(p, -1))));
    }
  }
  const Packet img = makeImage(7, 1, 0x01u);
  const Packet load = encode(loadCmd(7, img, 0, 16));
  LONGS_EQUAL(static_cast<int>(Reject::LengthMismatch), static_cast<int>(decode(resized(load, +1))));
  LONGS_EQUAL(static_cast<int>(Reject::LengthMismatch), static_cast<int>(decode(resized(load, -1))));
  // A LOAD cut below its 25-octet header (here: 19 octets, a VALIDATE's size) with code 1.
  Packet shortLoad = encode(simpleCmd(TcCode::Validate, 7));
  shortLoad[13] = static_cast<uint8_t>(TcCode::Load);
  reframe(shortLoad);
  LONGS_EQUAL(static_cast<int>(Reject::LengthMismatch), static_cast<int>(decode(shortLoad)));
}

// ACTIVATE octet 18 / DUMP octet 16 spare not 0 -> reserved_bits; output untouched.
TEST(TcCodecRejects, ActivateAndDumpSpareIsReservedBits) {
  Packet a = encode(activateCmd());
  a[18] = 0x80u;
  reframe(a);
  TableCommand out{};
  out.table_id = 0xBEEFu;
  LONGS_EQUAL(static_cast<int>(Reject::ReservedBits), static_cast<int>(decodeTableCommand(a.data(), a.size(), out)));
  LONGS_EQUAL(0xBEEF, out.table_id);
  Packet d = encode(dumpCmd());
  d[16] = 0x01u;
  reframe(d);
  LONGS_EQUAL(static_cast<int>(Reject::ReservedBits), static_cast<int>(decode(d)));
}

// An unknown code with a good CRC decodes (the service answers unknown_command), whatever its size.
TEST(TcCodecRejects, UnknownCodeDecodesWithItsRawValue) {
  for (uint8_t code : {uint8_t{0}, uint8_t{7}, uint8_t{0xFF}}) {
    Packet p = encode(simpleCmd(TcCode::Validate, 7));
    p[13] = code;
    reframe(p);
    TableCommand out{};
    LONGS_EQUAL(static_cast<int>(Reject::None), static_cast<int>(decodeTableCommand(p.data(), p.size(), out)));
    LONGS_EQUAL(code, static_cast<int>(out.code));
  }
}

// Encoder refusals (telecommands.hpp): unknown code, segment over 999 octets or without data,
// buffer too small, activation time not encodable as CUC.
TEST(TcCodecRejects, EncoderRefusals) {
  Packet buf(kMaxTcBytes + 16u);
  TableCommand unknown = simpleCmd(TcCode::Status, 0);
  unknown.code = static_cast<TcCode>(9);
  LONGS_EQUAL(0, encodeTableCommand(unknown, buf.data(), buf.size()));
  const Packet img = makeImage(7);
  TableCommand tooLong = loadCmd(7, img, 0, kMaxLoadSegmentBytes + 1u);
  LONGS_EQUAL(0, encodeTableCommand(tooLong, buf.data(), buf.size()));
  LONGS_EQUAL(kMaxTcBytes, encodeTableCommand(loadCmd(7, img, 0, kMaxLoadSegmentBytes), buf.data(), buf.size()));
  TableCommand noData = loadCmd(7, img, 0, 16);
  noData.data = nullptr;
  LONGS_EQUAL(0, encodeTableCommand(noData, buf.data(), buf.size()));
  TableCommand empty = loadCmd(7, img, 0, 0);
  empty.data = nullptr;  // no segment octets: nothing to read
  LONGS_EQUAL(kLoadOverheadBytes, encodeTableCommand(empty, buf.data(), buf.size()));
  LONGS_EQUAL(0, encodeTableCommand(simpleCmd(TcCode::Validate, 7), buf.data(), kValidateTcBytes - 1u));
  TableCommand late = activateCmd();
  late.activate_at_gps_s = 4294967296.0;  // 2^32 s
  LONGS_EQUAL(0, encodeTableCommand(late, buf.data(), buf.size()));
  late.activation = ActivationMode::NextCycle;  // mode 0 writes time 0, whatever the field holds
  LONGS_EQUAL(kActivateTcBytes, encodeTableCommand(late, buf.data(), buf.size()));
}

// TM decoders: the spare / undefined flag bits -> reserved_bits, the dump's length field
// against the total -> length_mismatch; the TM encoders' refusals.
TEST(TcCodecRejects, ServiceTmRefusals) {
  Packet buf(kMaxDumpTmBytes + 8u);
  AckTm ack{5, 1400000000.0, 17, 1, 0, 0};
  Packet a(buf.begin(), buf.begin() + static_cast<long>(encodeAckTm(ack, buf.data(), buf.size())));
  a[18] = 0x01u;
  reframe(a);
  AckTm ack_out{};
  LONGS_EQUAL(static_cast<int>(Reject::ReservedBits), static_cast<int>(decodeAckTm(a.data(), a.size(), ack_out)));

  StatusTm st{};
  st.t_s = 1400000000.0;
  st.status.activation_pending = true;
  st.status.pending_mode = ActivationMode::AtTime;
  st.status.pending_at_gps_s = 1400003600.0;
  Packet s(buf.begin(), buf.begin() + static_cast<long>(encodeStatusTm(st, buf.data(), buf.size())));
  CHECK(s.size() == kStatusTmBytes);
  LONGS_EQUAL(0x0C, s[15]);  // pending (bit 2) at a commanded time (bit 3)
  StatusTm st_out{};
  LONGS_EQUAL(static_cast<int>(Reject::None), static_cast<int>(decodeStatusTm(s.data(), s.size(), st_out)));
  CHECK(st_out.status.activation_pending);
  CHECK(st_out.status.pending_mode == ActivationMode::AtTime);
  s[15] = static_cast<uint8_t>(s[15] | 0x10u);
  reframe(s);
  LONGS_EQUAL(static_cast<int>(Reject::ReservedBits), static_cast<int>(decodeStatusTm(s.data(), s.size(), st_out)));
  st.status.pending_mode = ActivationMode::NextCycle;
  LONGS_EQUAL(kStatusTmBytes, encodeStatusTm(st, buf.data(), buf.size()));
  LONGS_EQUAL(0x04, buf[15]);
  st.status.pending_at_gps_s = -1.0;  // not a CUC
  LONGS_EQUAL(0, encodeStatusTm(st, buf.data(), buf.size()));

  const Packet img = makeImage(7);
  DumpTm dump{3, 1400000000.0, 1, 7, static_cast<uint16_t>(img.size()), 0, 64, img.data()};
  Packet d(buf.begin(), buf.begin() + static_cast<long>(encodeDumpTm(dump, buf.data(), buf.size())));
  CHECK(d.size() == kDumpOverheadBytes + 64u);
  DumpTm d_out{};
  LONGS_EQUAL(static_cast<int>(Reject::None), static_cast<int>(decodeDumpTm(d.data(), d.size(), d_out)));
  Packet spare = d;
  spare[14] = 0x01u;
  reframe(spare);
  LONGS_EQUAL(static_cast<int>(Reject::ReservedBits), static_cast<int>(decodeDumpTm(spare.data(), spare.size(), d_out)));
  Packet longer = resized(d, +1);  // 65 segment octets behind a length field of 64
  LONGS_EQUAL(static_cast<int>(Reject::LengthMismatch), static_cast<int>(decodeDumpTm(longer.data(), longer.size(), d_out)));
  DumpTm big = dump;
  big.length = static_cast<uint16_t>(kMaxTableImageSize + 1u);
  LONGS_EQUAL(0, encodeDumpTm(big, buf.data(), buf.size()));
  DumpTm noData = dump;
  noData.data = nullptr;
  LONGS_EQUAL(0, encodeDumpTm(noData, buf.data(), buf.size()));
  noData.length = 0;
  LONGS_EQUAL(kDumpOverheadBytes, encodeDumpTm(noData, buf.data(), buf.size()));
}

// Every service TM encoder refuses a buffer one octet short of its packet (nothing meaningful
// written) and encodes into the exact size; the status flags carry "active table expired" (bit 1).
TEST(TcCodecRejects, TmEncodersRefuseShortBuffer) {
  Packet buf(kMaxDumpTmBytes);
  const AckTm ack{5, 1400000000.0, 17, 1, 0, 0};
  LONGS_EQUAL(0, encodeAckTm(ack, buf.data(), kAckTmBytes - 1u));
  LONGS_EQUAL(kAckTmBytes, encodeAckTm(ack, buf.data(), kAckTmBytes));
  const EventTm ev{6, 1400000000.0, TableEvent{TableEventId::Activated, 0, 42, 0}};
  LONGS_EQUAL(0, encodeEventTm(ev, buf.data(), kEventTmBytes - 1u));
  LONGS_EQUAL(kEventTmBytes, encodeEventTm(ev, buf.data(), kEventTmBytes));
  StatusTm st{};
  st.t_s = 1400000000.0;
  st.status.has_active = true;
  st.status.active_expired = true;
  LONGS_EQUAL(0, encodeStatusTm(st, buf.data(), kStatusTmBytes - 1u));
  LONGS_EQUAL(kStatusTmBytes, encodeStatusTm(st, buf.data(), kStatusTmBytes));
  LONGS_EQUAL(0x03, buf[15]);
  StatusTm st_out{};
  LONGS_EQUAL(static_cast<int>(Reject::None), static_cast<int>(decodeStatusTm(buf.data(), kStatusTmBytes, st_out)));
  CHECK(st_out.status.has_active && st_out.status.active_expired && !st_out.status.activation_pending);
  const Packet img = makeImage(7);
  const DumpTm dump{3, 1400000000.0, 1, 7, static_cast<uint16_t>(img.size()), 0, 64, img.data()};
  LONGS_EQUAL(0, encodeDumpTm(dump, buf.data(), kDumpOverheadBytes + 63u));
  LONGS_EQUAL(kDumpOverheadBytes + 64u, encodeDumpTm(dump, buf.data(), kDumpOverheadBytes + 64u));
}

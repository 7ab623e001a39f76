// Table-service TC and TM codec. Byte tables: docs/icd/telecommands.md.
#include "codec/telecommands.hpp"

#include "codec/frame.hpp"
#include "codec/space_packet.hpp"

#include "common/portability.hpp"

namespace lfe::hal {
namespace {

// Total octets of a TC with this code (LOAD: its header part; the segment comes on top).
size_t tcBytes(uint8_t code) {
  switch (static_cast<TcCode>(code)) {
    case TcCode::Load: return kLoadOverheadBytes;
    case TcCode::Validate: return kValidateTcBytes;
    case TcCode::Activate: return kActivateTcBytes;
    case TcCode::Abort: return kAbortTcBytes;
    case TcCode::Dump: return kDumpTcBytes;
    case TcCode::Status: return kStatusTcBytes;
  }
  return 0;
}

// Segment header shared by LOAD (after code/spare) and the dump TM (after which/spare).
void putSegment(uint8_t* p, uint16_t table_id, uint16_t image_length, uint16_t offset,
                uint16_t length, const uint8_t* data) {
  putU16(p + 0, table_id);
  putU16(p + 2, image_length);
  putU16(p + 4, offset);
  putU16(p + 6, length);
  for (size_t i = 0; i < length; ++i) p[8 + i] = data[i];
}

}  // namespace

size_t encodeTableCommand(const TableCommand& cmd, uint8_t* buf, size_t cap) {
  const uint8_t code = static_cast<uint8_t>(cmd.code);
  size_t total = tcBytes(code);
  if (total == 0u) return 0;
  if (cmd.code == TcCode::Load) {
    if (cmd.length > kMaxLoadSegmentBytes || (cmd.length > 0u && cmd.data == nullptr)) return 0;
    total += cmd.length;
  }
  if (!beginPacket(buf, cap, total, kApidTableTc, cmd.seq_count, cmd.t_s, true)) return 0;
  putU8(buf + tc_offset::kCode, code);
  putU8(buf + tc_offset::kSpare, 0u);
  switch (cmd.code) {
    case TcCode::Load:
      putSegment(buf + tc_offset::kTableId, cmd.table_id, cmd.image_length, cmd.offset, cmd.length,
                 cmd.data);
      break;
    case TcCode::Activate:
      putU16(buf + tc_offset::kTableId, cmd.table_id);
      putU8(buf + tc_offset::kActMode, static_cast<uint8_t>(cmd.activation));
      putU8(buf + tc_offset::kActSpare, 0u);
      if (!putCuc(buf + tc_offset::kActTime,
                  cmd.activation == ActivationMode::AtTime ? cmd.activate_at_gps_s : 0.0)) {
        return 0;
      }
      break;
    case TcCode::Validate:
    case TcCode::Abort: putU16(buf + tc_offset::kTableId, cmd.table_id); break;
    case TcCode::Dump:
      putU8(buf + tc_offset::kDumpWhich, static_cast<uint8_t>(cmd.dump_which));
      putU8(buf + tc_offset::kDumpSpare, 0u);
      putU16(buf + tc_offset::kDumpSegBytes, cmd.dump_segment_bytes);
      break;
    case TcCode::Status: break;
  }
  return finishPacket(buf, total);
}

Reject decodeTableCommand(const uint8_t* buf, size_t len, TableCommand& out) {
  uint16_t apid = 0;
  const Reject frame =
      checkFrame(buf, len, true, kApidTableTc, kApidTableTc, kStatusTcBytes, kMaxTcBytes, apid);
  if (frame != Reject::None) return frame;
  const uint8_t code = getU8(buf + tc_offset::kCode);
  if (getU8(buf + tc_offset::kSpare) != 0u) return Reject::ReservedBits;
  const size_t need = tcBytes(code);
  TableCommand c{};
  c.code = static_cast<TcCode>(code);
  c.seq_count = static_cast<uint16_t>(getU16(buf + 2) & kSeqCountMask);
  c.t_s = getCuc(buf + kCucOffset);
  if (need == 0u) {  // unknown code: the service answers unknown_command
    out = c;
    return Reject::None;
  }
  if (len < need) return Reject::LengthMismatch;
  switch (c.code) {
    case TcCode::Load:
      c.table_id = getU16(buf + tc_offset::kTableId);
      c.image_length = getU16(buf + tc_offset::kImageLength);
      c.offset = getU16(buf + tc_offset::kSegOffset);
      c.length = getU16(buf + tc_offset::kSegLength);
      if (len != need + c.length) return Reject::LengthMismatch;
      c.data = buf + tc_offset::kData;
      break;
    case TcCode::Activate:
      if (len != need) return Reject::LengthMismatch;
      if (getU8(buf + tc_offset::kActSpare) != 0u) return Reject::ReservedBits;
      c.table_id = getU16(buf + tc_offset::kTableId);
      c.activation = static_cast<ActivationMode>(getU8(buf + tc_offset::kActMode));
      c.activate_at_gps_s = getCuc(buf + tc_offset::kActTime);
      break;
    case TcCode::Validate:
    case TcCode::Abort:
      if (len != need) return Reject::LengthMismatch;
      c.table_id = getU16(buf + tc_offset::kTableId);
      break;
    case TcCode::Dump:
      if (len != need) return Reject::LengthMismatch;
      if (getU8(buf + tc_offset::kDumpSpare) != 0u) return Reject::ReservedBits;
      c.dump_which = static_cast<DumpWhich>(getU8(buf + tc_offset::kDumpWhich));
      c.dump_segment_bytes = getU16(buf + tc_offset::kDumpSegBytes);
      break;
    case TcCode::Status:
      if (len != need) return Reject::LengthMismatch;
      break;
  }
  out = c;
  return Reject::None;
}

size_t encodeAckTm(const AckTm& in, uint8_t* buf, size_t cap) {
  if (!beginPacket(buf, cap, kAckTmBytes, kApidTableAck, in.seq_count, in.t_s)) return 0;
  putU16(buf + 13, in.tc_seq_count);
  putU8(buf + 15, in.command);
  putU8(buf + 16, in.reason);
  putU8(buf + 17, in.detail);
  putU8(buf + 18, 0u);
  return finishPacket(buf, kAckTmBytes);
}

Reject decodeAckTm(const uint8_t* buf, size_t len, AckTm& out) {
  uint16_t apid = 0;
  const Reject frame = checkFrame(buf, len, kApidTableAck, kApidTableAck, kAckTmBytes, apid);
  if (frame != Reject::None) return frame;
  if (getU8(buf + 18) != 0u) return Reject::ReservedBits;
  out = AckTm{static_cast<uint16_t>(getU16(buf + 2) & kSeqCountMask), getCuc(buf + kCucOffset),
              getU16(buf + 13), getU8(buf + 15), getU8(buf + 16), getU8(buf + 17)};
  return Reject::None;
}

size_t encodeEventTm(const EventTm& in, uint8_t* buf, size_t cap) {
  if (!beginPacket(buf, cap, kEventTmBytes, kApidTableEvent, in.seq_count, in.t_s)) return 0;
  putU8(buf + 13, static_cast<uint8_t>(in.event.id));
  putU8(buf + 14, in.event.detail);
  putU16(buf + 15, in.event.table_id);
  putU32(buf + 17, in.event.aux);
  return finishPacket(buf, kEventTmBytes);
}

Reject decodeEventTm(const uint8_t* buf, size_t len, EventTm& out) {
  uint16_t apid = 0;
  const Reject frame = checkFrame(buf, len, kApidTableEvent, kApidTableEvent, kEventTmBytes, apid);
  if (frame != Reject::None) return frame;
  out.seq_count = static_cast<uint16_t>(getU16(buf + 2) & kSeqCountMask);
  out.t_s = getCuc(buf + kCucOffset);
  out.event = TableEvent{static_cast<TableEventId>(getU8(buf + 13)), getU8(buf + 14),
                         getU16(buf + 15), getU32(buf + 17)};
  return Reject::None;
}

namespace {
constexpr uint8_t kStatusHasActive = 0x01u, kStatusExpired = 0x02u, kStatusPending = 0x04u,
                  kStatusPendingAtTime = 0x08u, kStatusFlagsDefined = 0x0Fu;
}

size_t encodeStatusTm(const StatusTm& in, uint8_t* buf, size_t cap) {
  if (!beginPacket(buf, cap, kStatusTmBytes, kApidTableStatus, in.seq_count, in.t_s)) return 0;
  const TableServiceStatus& s = in.status;
  uint8_t flags = static_cast<uint8_t>(s.has_active ? kStatusHasActive : 0u);
  flags = static_cast<uint8_t>(flags | (s.active_expired ? kStatusExpired : 0u));
  flags = static_cast<uint8_t>(flags | (s.activation_pending ? kStatusPending : 0u));
  flags = static_cast<uint8_t>(
      flags | (s.activation_pending && s.pending_mode == ActivationMode::AtTime ? kStatusPendingAtTime : 0u));
  putU16(buf + 13, s.active_table_id);
  putU8(buf + 15, flags);
  putU8(buf + 16, static_cast<uint8_t>(s.buffer_state));
  putU16(buf + 17, s.inactive_table_id);
  putU16(buf + 19, s.inactive_image_length);
  putU16(buf + 21, s.inactive_bytes_loaded);
  if (!putCuc(buf + 23, s.pending_at_gps_s)) return 0;
  putU8(buf + 30, static_cast<uint8_t>(s.store_status));
  putU8(buf + 31, s.last_table_status);
  putU32(buf + 32, s.store_sequence);
  putU16(buf + 36, s.tc_accepted);
  putU16(buf + 38, s.tc_rejected);
  return finishPacket(buf, kStatusTmBytes);
}

Reject decodeStatusTm(const uint8_t* buf, size_t len, StatusTm& out) {
  uint16_t apid = 0;
  const Reject frame = checkFrame(buf, len, kApidTableStatus, kApidTableStatus, kStatusTmBytes, apid);
  if (frame != Reject::None) return frame;
  const uint8_t flags = getU8(buf + 15);
  if ((flags & static_cast<uint8_t>(~kStatusFlagsDefined)) != 0u) return Reject::ReservedBits;
  TableServiceStatus s{};
  s.active_table_id = getU16(buf + 13);
  s.has_active = (flags & kStatusHasActive) != 0u;
  s.active_expired = (flags & kStatusExpired) != 0u;
  s.activation_pending = (flags & kStatusPending) != 0u;
  s.pending_mode = (flags & kStatusPendingAtTime) != 0u ? ActivationMode::AtTime : ActivationMode::NextCycle;
  s.buffer_state = static_cast<BufferState>(getU8(buf + 16));
  s.inactive_table_id = getU16(buf + 17);
  s.inactive_image_length = getU16(buf + 19);
  s.inactive_bytes_loaded = getU16(buf + 21);
  s.pending_at_gps_s = getCuc(buf + 23);
  s.store_status = static_cast<StoreHealth>(getU8(buf + 30));
  s.last_table_status = getU8(buf + 31);
  s.store_sequence = getU32(buf + 32);
  s.tc_accepted = getU16(buf + 36);
  s.tc_rejected = getU16(buf + 38);
  out.seq_count = static_cast<uint16_t>(getU16(buf + 2) & kSeqCountMask);
  out.t_s = getCuc(buf + kCucOffset);
  out.status = s;
  return Reject::None;
}

size_t encodeDumpTm(const DumpTm& in, uint8_t* buf, size_t cap) {
  if (in.length > kMaxTableImageSize || (in.length > 0u && in.data == nullptr)) return 0;
  const size_t total = kDumpOverheadBytes + in.length;
  if (!beginPacket(buf, cap, total, kApidTableDump, in.seq_count, in.t_s)) return 0;
  putU8(buf + 13, in.which);
  putU8(buf + 14, 0u);
  putSegment(buf + 15, in.table_id, in.image_length, in.offset, in.length, in.data);
  return finishPacket(buf, total);
}

Reject decodeDumpTm(const uint8_t* buf, size_t len, DumpTm& out) {
  uint16_t apid = 0;
  const Reject frame = checkFrame(buf, len, false, kApidTableDump, kApidTableDump,
                                  kDumpOverheadBytes, kMaxDumpTmBytes, apid);
  if (frame != Reject::None) return frame;
  if (getU8(buf + 14) != 0u) return Reject::ReservedBits;
  DumpTm d{};
  d.seq_count = static_cast<uint16_t>(getU16(buf + 2) & kSeqCountMask);
  d.t_s = getCuc(buf + kCucOffset);
  d.which = getU8(buf + 13);
  d.table_id = getU16(buf + 15);
  d.image_length = getU16(buf + 17);
  d.offset = getU16(buf + 19);
  d.length = getU16(buf + 21);
  if (len != kDumpOverheadBytes + d.length) return Reject::LengthMismatch;
  d.data = buf + 23;
  out = d;
  return Reject::None;
}

}  // namespace lfe::hal

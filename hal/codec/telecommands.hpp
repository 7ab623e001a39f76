// Table-service telecommands (TC, APID 0x130) and their telemetry: acknowledgement (0x131),
// table event (0x132), status report (0x133), dump segment (0x134). Byte tables:
// docs/icd/telecommands.md. The one codec for them: board (decode TC, encode TM), ground tools
// (encode TC, decode TM) and the replay.
//
// TC: primary header (type 1) | CUC release time (7) | command code u8 | spare u8 | arguments |
// CRC-16. The decoder check order is the mission's (docs/icd/README.md) with the TC type bit and
// a variable length bounded by kMaxTcBytes; after the CRC: a spare octet not 0 -> ReservedBits,
// a length that is not the command's -> LengthMismatch. An unknown command code decodes (None)
// with cmd.code holding the raw value: the table service answers unknown_command.
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/config.hpp"
#include "common/types.hpp"
#include "table/table.hpp"
#include "uplink/table_messages.hpp"

namespace lfe::hal {

// APIDs and the board's bound on a TC packet (the ground may choose any smaller --max-packet):
// fsw/common/config.hpp.
constexpr uint16_t kApidTableTc = config::kApidTableTc;
constexpr uint16_t kApidTableAck = config::kApidTableAck;
constexpr uint16_t kApidTableEvent = config::kApidTableEvent;
constexpr uint16_t kApidTableStatus = config::kApidTableStatus;
constexpr uint16_t kApidTableDump = config::kApidTableDump;
constexpr size_t kMaxTcBytes = config::kMaxTcBytes;
constexpr size_t kLoadOverheadBytes = 25;   // LOAD total = 25 + segment octets
constexpr size_t kMaxLoadSegmentBytes = kMaxTcBytes - kLoadOverheadBytes;  // 999
constexpr size_t kValidateTcBytes = 19, kActivateTcBytes = 28, kAbortTcBytes = 19,
                 kDumpTcBytes = 21, kStatusTcBytes = 17;
constexpr size_t kAckTmBytes = 21, kEventTmBytes = 23, kStatusTmBytes = 42;
constexpr size_t kDumpOverheadBytes = 25;   // dump TM total = 25 + segment octets
constexpr size_t kMaxDumpTmBytes = kDumpOverheadBytes + kMaxTableImageSize;

// Offsets (docs/icd/telecommands.md).
namespace tc_offset {
constexpr size_t kCode = 13, kSpare = 14, kTableId = 15, kImageLength = 17, kSegOffset = 19,
                 kSegLength = 21, kData = 23;
constexpr size_t kActMode = 17, kActSpare = 18, kActTime = 19;
constexpr size_t kDumpWhich = 15, kDumpSpare = 16, kDumpSegBytes = 17;
}  // namespace tc_offset

struct AckTm {
  uint16_t seq_count;
  double t_s;            // [s GPS] cycle epoch at which the TC was handled
  uint16_t tc_seq_count; // the TC's sequence count
  uint8_t command;       // the TC's command code (0 when unreadable)
  uint8_t reason;        // lfe::AckReason
  uint8_t detail;        // Reject code (invalid_packet) or TableStatus (validation_failed)
};

struct EventTm {
  uint16_t seq_count;
  double t_s;
  TableEvent event;
};

struct StatusTm {
  uint16_t seq_count;
  double t_s;
  TableServiceStatus status;
};

// One dump segment: the octets [offset, offset + length) of an image of image_length octets.
struct DumpTm {
  uint16_t seq_count;
  double t_s;
  uint8_t which;         // lfe::DumpWhich
  uint16_t table_id;
  uint16_t image_length;
  uint16_t offset;
  uint16_t length;
  const uint8_t* data;   // encode: source octets; decode: points into the packet
};

// TC encoder (ground, tests). Uses the fields of cmd that its code needs; returns 0 when cap is
// too small, the segment longer than kMaxLoadSegmentBytes, the code unknown or a time not
// encodable.
size_t encodeTableCommand(const TableCommand& cmd, uint8_t* buf, size_t cap);
Reject decodeTableCommand(const uint8_t* buf, size_t len, TableCommand& out);

size_t encodeAckTm(const AckTm& in, uint8_t* buf, size_t cap);
Reject decodeAckTm(const uint8_t* buf, size_t len, AckTm& out);
size_t encodeEventTm(const EventTm& in, uint8_t* buf, size_t cap);
Reject decodeEventTm(const uint8_t* buf, size_t len, EventTm& out);
size_t encodeStatusTm(const StatusTm& in, uint8_t* buf, size_t cap);
Reject decodeStatusTm(const uint8_t* buf, size_t len, StatusTm& out);
size_t encodeDumpTm(const DumpTm& in, uint8_t* buf, size_t cap);
Reject decodeDumpTm(const uint8_t* buf, size_t len, DumpTm& out);

}  // namespace lfe::hal

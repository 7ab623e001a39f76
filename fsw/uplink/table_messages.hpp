// The table service's messages: the telecommands it takes, the acknowledgement reasons, the
// events and the status report it gives, and the dump segments, as docs/icd/telecommands.md
// defines their fields. They are the contract between the service (fsw/uplink/table_service.hpp)
// and the one codec that puts them on the wire (hal/codec/telecommands.hpp). The codec depends on
// this header, not on the service, and the service knows no wire format. The types stay in fsw/
// because the service must see them and fsw/ includes nothing from hal/ (docs/architecture.md).
#pragma once

#include <cstdint>

namespace lfe {

// Telecommand codes of the table service (docs/icd/telecommands.md).
enum class TcCode : uint8_t { Load = 1, Validate = 2, Activate = 3, Abort = 4, Dump = 5, Status = 6 };

// Acknowledgement reason (0 = accepted), in the manner of ECSS PUS service 1.
enum class AckReason : uint8_t {
  Accepted = 0,
  InvalidPacket = 1,         // the TC decoder refused the packet (detail = lfe::Reject code)
  UnknownCommand = 2,
  BadArgument = 3,           // reserved octets, activation mode, dump selector, segment size
  WrongTableId = 4,          // the command names another table than the inactive buffer holds
  OutOfBounds = 5,           // segment beyond the image length, or image length impossible
  SegmentConflict = 6,       // overlap with different octets, or another image length
  Incomplete = 7,            // validate/activate with octets still missing
  ValidationFailed = 8,      // detail = lfe::TableStatus
  NotValidated = 9,          // activate of a buffer not (successfully) validated
  ModifiedAfterValidation = 10,  // the buffer's CRC-32 differs from the one seen at validation
  BufferEmpty = 11,          // nothing to validate / activate / abort / dump
  Busy = 12,                 // an activation is pending, or the buffer is needed for a dump
  TimeInPast = 13,           // commanded activation time before the current cycle epoch
  kCount = 14
};

// Table events (docs/icd/telecommands.md, event TM).
enum class TableEventId : uint8_t {
  Loaded = 1,             // the last missing octet of the image arrived
  ValidatedOk = 2,
  ValidationFailed = 3,   // detail = TableStatus
  Activated = 4,
  Aborted = 5,
  Expired = 6,            // the active table reached valid_until: no longer applied
  StoreRestored = 7,      // detail = store slot, aux = sequence number
  StoreCorrupt = 8,       // detail = slot (0, 1) or 2 = both / none valid
  StoreWriteFailed = 9,   // the active table could not be saved (detail = slot)
  ActivationFailed = 10   // decode at the switch failed (detail = TableStatus); nothing changed
};

struct TableEvent {
  TableEventId id;
  uint8_t detail;
  uint16_t table_id;
  uint32_t aux;
};

// Inactive buffer state.
enum class BufferState : uint8_t { Empty = 0, Loading = 1, Complete = 2, Validated = 3, Failed = 4 };

enum class ActivationMode : uint8_t { NextCycle = 0, AtTime = 1 };
enum class DumpWhich : uint8_t { Active = 0, Inactive = 1 };

// A decoded table-service telecommand (hal/codec/telecommands.hpp encodes and decodes it).
struct TableCommand {
  TcCode code;
  uint16_t seq_count;        // CCSDS sequence count of the TC (echoed in the acknowledgement)
  double t_s;                // [s GPS] release time (CUC of the TC)
  uint16_t table_id;         // Load, Validate, Activate, Abort
  uint16_t image_length;     // Load: total image octets
  uint16_t offset;           // Load: first octet of the segment
  uint16_t length;           // Load: segment octets
  const uint8_t* data;       // Load: segment octets (points into the packet; not owned)
  ActivationMode activation; // Activate
  double activate_at_gps_s;  // Activate AtTime: [s GPS] first cycle epoch at or after which to switch
  DumpWhich dump_which;      // Dump
  uint16_t dump_segment_bytes;  // Dump: octets per dump TM segment
};

// Health of the table store behind the service (hal/store keeps two copies of the active image in
// non-volatile memory; the status report carries it). Values as in docs/icd/telecommands.md.
enum class StoreHealth : uint8_t {
  Ok = 0,           // restored from the newest copy, the other copy valid or empty
  OneCopyBad = 1,   // one copy corrupt: restored from the other
  NoValidCopy = 2,  // no copy valid (at least one corrupt): no correction
  Empty = 3,        // never written: no correction
  WriteFailed = 4   // the last save failed (the previous copy remains)
};

struct TableServiceStatus {
  uint16_t active_table_id;   // 0: none
  bool has_active;
  bool active_expired;
  BufferState buffer_state;
  uint16_t inactive_table_id;
  uint16_t inactive_image_length;
  uint16_t inactive_bytes_loaded;
  bool activation_pending;
  ActivationMode pending_mode;
  double pending_at_gps_s;
  StoreHealth store_status;
  uint32_t store_sequence;
  uint16_t tc_accepted;
  uint16_t tc_rejected;
  uint8_t last_table_status;  // TableStatus of the last validation
};

// A dump TM segment to send (the runner encodes it; LOAD's segment fields).
struct DumpSegment {
  const uint8_t* data;  // image octets [offset, offset + length)
  uint16_t table_id;
  uint16_t image_length;
  uint16_t offset;
  uint16_t length;
  DumpWhich which;
};

}  // namespace lfe

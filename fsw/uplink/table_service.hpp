// Coefficient-table uplink lifecycle on board (cFE Table Services as the model): segmented load
// into an inactive raw image buffer, validate with the table checker, activate at a cycle
// boundary or a commanded GPS time, abort, dump, status, and the table events.
// Requirement IDs: docs/design/uplink.md (UPL-xxx). Packets: docs/icd/telecommands.md.
//
// Bounded work per cycle (UPL-019): a telecommand is started by begin() (argument and state checks
// only) and its work (LOAD's conflict check and copy, VALIDATE's checks and decode, ACTIVATE's
// re-check, DUMP's encode and segments) proceeds in runSlice(), one slice per cycle: at most
// kSliceOctets octets of CRC / comparison / copy, one axis of coefficients, or one dump segment of
// at most kMaxDumpSegmentBytes. One telecommand at a time; it is acknowledged when it completes.
//
// Memory: the inactive buffer is the raw image (kMaxValidTableImageSize octets) and a bitmap of
// the octets loaded; VALIDATE decodes into the Compensator's standby slot
// (Compensator::standbyTable), which the switch makes active with Compensator::activateStandby
// at a cycle boundary (cycleBoundary()): an index switch, so the cycle never sees a half-loaded
// table. No heap, no exceptions, bounded loops.
#pragma once

#include <cstddef>
#include <cstdint>

#include "compensator/compensator.hpp"
#include "table/table.hpp"
#include "uplink/table_messages.hpp"

namespace lfe {

class TableService {
 public:
  static constexpr int kMaxEvents = config::kMaxTableEvents;
  static constexpr uint16_t kMinDumpSegmentBytes = config::kMinDumpSegmentBytes;
  // Per cycle at most this many octets of CRC, of LOAD comparison or of LOAD copy (the checker's
  // CRC slice), or one axis of coefficient checks and decode, or one dump segment.
  static constexpr size_t kSliceOctets = kCrcSliceOctets;
  // The dump TM segment cap (a DUMP asking for more gets segments of this size): one per cycle.
  static constexpr uint16_t kMaxDumpSegmentBytes = config::kMaxDumpSegmentBytes;
  // Slices of the longest telecommand (handle()'s bound): VALIDATE 75, DUMP active 70 at 1,496 octets.
  static constexpr int kMaxSlicesPerTc = 256;

  TableService();

  // Starts one telecommand at the current cycle epoch t_now_s: argument and state checks only
  // (bounded). Returns true when the TC is complete (every refusal, ABORT, STATUS): reason and
  // detail (the Reject/TableStatus detail, 0 otherwise) are its acknowledgement. Returns false when
  // its work continues in runSlice() (tcInProgress()); no other TC may begin until it completes.
  bool begin(const TableCommand& cmd, double t_now_s, Compensator& comp, AckReason& reason,
             uint8_t& detail);
  // Once per cycle, after cycleBoundary(): one bounded slice of the TC in progress, or else of the
  // pending activation's verification. Returns true when the TC in progress completed in this
  // slice: reason and detail are its acknowledgement. A DUMP slice yields a segment
  // (takeDumpSegment). Never touches the Compensator.
  bool runSlice(Compensator& comp, AckReason& reason, uint8_t& detail);
  bool tcInProgress() const { return job_ != Job::None; }
  // The dump segment the last runSlice produced, if any (valid until the next runSlice).
  bool takeDumpSegment(DumpSegment& out);
  // A whole TC at once: begin, then runSlice until it completes (tests, fuzzing, ground models;
  // the board's runner uses begin/runSlice). Dump segments are discarded.
  AckReason handle(const TableCommand& cmd, double t_now_s, Compensator& comp,
                   uint8_t& detail);
  // An invalid TC packet (decoder refusal): counted as rejected.
  void countInvalidPacket() { ++tc_rejected_; }

  // At each cycle boundary, before Compensator::step(t_s): performs a due activation (the only
  // place the active table changes: activateStandby, an index switch) and the
  // expiry check. Returns true when a table was activated this call; image()/imageLength() then
  // hold its image until the next Load. Due: mode 0 once a verification pass of the image and the
  // standby has completed clean after the ACTIVATE's acknowledgement, mode 1 at the first epoch
  // >= the commanded time with such a pass completed.
  bool cycleBoundary(double t_s, Compensator& comp);

  // Events since the last call (oldest first). Returns their number; overflowing events are
  // counted in eventsLost().
  int takeEvents(TableEvent* out, int capacity);
  void postEvent(TableEventId id, uint8_t detail, uint16_t table_id, uint32_t aux);
  uint32_t eventsLost() const { return events_lost_; }

  // Raw image access for the store (restore at start) and dumps: the buffer and its length.
  // scratch() gives the buffer only while it is Empty (nullptr otherwise) and marks nothing.
  const uint8_t* image() const { return buf_; }
  size_t imageLength() const { return image_length_; }
  uint8_t* scratch() { return state_ == BufferState::Empty && !pending_ && job_ == Job::None ? buf_ : nullptr; }
  // Fault injection (tests, ground integration benches): the octets of the inactive buffer as
  // memory, e.g. to model an upset after validation (the standby decoded table is
  // Compensator::standbyTable). Flight code never calls it.
  uint8_t* rawBufferForFaultInjection() { return buf_; }

  void setStoreHealth(StoreHealth health, uint32_t sequence) {
    store_status_ = health;
    store_sequence_ = sequence;
  }
  TableServiceStatus status(const Compensator& comp) const;
  BufferState bufferState() const { return state_; }

 private:
  enum class Job : uint8_t { None, LoadCheck, LoadCopy, Validate, ValidateSeal, ActivateVerify, DumpEncode, DumpSend };
  AckReason beginLoad(const TableCommand& cmd);
  AckReason beginValidate(const TableCommand& cmd, Compensator& comp);
  AckReason beginActivate(const TableCommand& cmd, double t_now_s, uint8_t& detail);
  AckReason beginAbort(const TableCommand& cmd);
  AckReason beginDump(const TableCommand& cmd, const Compensator& comp);
  bool sliceLoad(AckReason& reason);
  bool sliceValidate(const Compensator& comp, AckReason& reason, uint8_t& detail);
  bool sliceActivate(const Compensator& comp, AckReason& reason);
  bool sliceDump(AckReason& reason);
  bool verifySlice(const Compensator& comp, bool& clean);  // one slice of a verification pass; true at its end
  void resetVerification() {
    verify_pos_ = 0;
    verify_reg_ = kCrc32Init;
    verify_raw_ok_ = false;
  }
  void count(AckReason r);
  void clear();

  uint8_t buf_[kMaxValidTableImageSize];
  uint8_t loaded_[(kMaxValidTableImageSize + 7) / 8];  // Loading: bit i set when octet i is received
  TableChecker checker_;   // VALIDATE
  TableEncoder encoder_;   // DUMP of the active table
  BufferState state_;
  uint16_t table_id_;
  uint16_t image_length_;
  uint16_t bytes_loaded_;
  uint32_t validated_crc_;  // CRC-32 of the image when it was validated
  uint32_t standby_crc_;    // CRC-32 of the Compensator's standby slot, sealed at validation
  uint8_t last_table_status_;
  bool pending_;
  bool verified_;           // a clean verification pass since the ACTIVATE was acknowledged
  ActivationMode pending_mode_;
  double pending_at_s_;
  uint16_t expired_reported_id_;
  bool expired_reported_;
  StoreHealth store_status_;
  uint32_t store_sequence_;
  uint16_t tc_accepted_;
  uint16_t tc_rejected_;
  // The TC in progress.
  Job job_;
  bool dump_ready_;
  uint16_t pos_;            // LOAD: next octet; DUMP: next segment offset; seal: next standby octet
  uint16_t end_;            // LOAD: segment end; DUMP: image length
  uint16_t job_id_;         // DUMP: the table id
  uint16_t seg_bytes_;      // DUMP: segment octets
  DumpWhich dump_which_;
  ActivationMode act_mode_;
  double act_at_s_;         // ACTIVATE: commanded time, and the epoch the TC began at
  double act_now_s_;
  const uint8_t* load_data_;  // LOAD: the segment (in the runner's held TC packet)
  uint16_t load_offset_;
  uint32_t seal_reg_;
  uint16_t verify_pos_;     // verification pass: octet of image ++ standby
  uint32_t verify_reg_;
  bool verify_raw_ok_;
  DumpSegment dump_seg_;
  TableEvent events_[kMaxEvents];
  int n_events_;
  uint32_t events_lost_;
};

// Stable snake_case names (summaries, reports).
const char* ackReasonName(AckReason r);
const char* tableEventName(TableEventId e);

}  // namespace lfe

// Table service: see table_service.hpp and docs/design/uplink.md.
#include "uplink/table_service.hpp"

#include <cstring>

#include "common/portability.hpp"
#include "table/crc32.hpp"

namespace lfe {

TableService::TableService()
    : buf_(),
      loaded_(),
      state_(BufferState::Empty),
      table_id_(0),
      image_length_(0),
      bytes_loaded_(0),
      validated_crc_(0),
      standby_crc_(0),
      last_table_status_(0),
      pending_(false),
      verified_(false),
      pending_mode_(ActivationMode::NextCycle),
      pending_at_s_(0.0),
      expired_reported_id_(0),
      expired_reported_(false),
      store_status_(StoreHealth::Ok),
      store_sequence_(0),
      tc_accepted_(0),
      tc_rejected_(0),
      job_(Job::None),
      dump_ready_(false),
      pos_(0),
      end_(0),
      job_id_(0),
      seg_bytes_(0),
      dump_which_(DumpWhich::Active),
      act_mode_(ActivationMode::NextCycle),
      act_at_s_(0.0),
      act_now_s_(0.0),
      load_data_(nullptr),
      load_offset_(0),
      seal_reg_(kCrc32Init),
      verify_pos_(0),
      verify_reg_(kCrc32Init),
      verify_raw_ok_(false),
      dump_seg_(),
      events_(),
      n_events_(0),
      events_lost_(0) {}

void TableService::clear() {
  std::memset(loaded_, 0, sizeof loaded_);
  state_ = BufferState::Empty;
  table_id_ = 0;
  image_length_ = 0;
  bytes_loaded_ = 0;
  validated_crc_ = 0;
  standby_crc_ = 0;
  pending_ = false;
  verified_ = false;
  resetVerification();
}

void TableService::postEvent(TableEventId id, uint8_t detail, uint16_t table_id, uint32_t aux) {
  if (n_events_ >= kMaxEvents) {
    ++events_lost_;
    return;
  }
  events_[n_events_] = TableEvent{id, detail, table_id, aux};
  ++n_events_;
}

int TableService::takeEvents(TableEvent* out, int capacity) {
  const int n = n_events_ < capacity ? n_events_ : capacity;
  for (int i = 0; i < n; ++i) out[i] = events_[i];
  for (int i = n; i < n_events_; ++i) events_[i - n] = events_[i];  // keep what did not fit
  n_events_ -= n;
  return n;
}

void TableService::count(AckReason r) {
  if (r == AckReason::Accepted) {
    ++tc_accepted_;
  } else {
    ++tc_rejected_;
  }
}

bool TableService::begin(const TableCommand& cmd, double t_now_s, Compensator& comp,
                         AckReason& reason, uint8_t& detail) {
  detail = 0;
  reason = AckReason::Busy;
  if (job_ != Job::None) {  // the caller's bug: one TC at a time (the runner holds the next one)
    count(reason);
    return true;
  }
  reason = AckReason::UnknownCommand;
  switch (cmd.code) {
    case TcCode::Load: reason = beginLoad(cmd); break;
    case TcCode::Validate: reason = beginValidate(cmd, comp); break;
    case TcCode::Activate: reason = beginActivate(cmd, t_now_s, detail); break;
    case TcCode::Abort: reason = beginAbort(cmd); break;
    case TcCode::Dump: reason = beginDump(cmd, comp); break;
    case TcCode::Status: reason = AckReason::Accepted; break;
  }
  if (job_ != Job::None) return false;  // accepted so far: the work follows in runSlice()
  count(reason);
  return true;
}

bool TableService::runSlice(Compensator& comp, AckReason& reason, uint8_t& detail) {
  dump_ready_ = false;
  reason = AckReason::Accepted;
  detail = 0;
  bool done = false;
  switch (job_) {
    case Job::None:
      if (pending_) {  // the pending activation's verification, pass after pass (UPL-007)
        bool clean = false;
        if (verifySlice(comp, clean)) {
          if (clean) {
            verified_ = true;
          } else {  // an upset while pending: never activated
            pending_ = false;
            verified_ = false;
            state_ = BufferState::Failed;
            postEvent(TableEventId::ActivationFailed, static_cast<uint8_t>(TableStatus::BadCrc), table_id_, 0);
          }
        }
      }
      return false;
    case Job::LoadCheck:
    case Job::LoadCopy: done = sliceLoad(reason); break;
    case Job::Validate:
    case Job::ValidateSeal: done = sliceValidate(comp, reason, detail); break;
    case Job::ActivateVerify: done = sliceActivate(comp, reason); break;
    case Job::DumpEncode:
    case Job::DumpSend: done = sliceDump(reason); break;
  }
  if (done) {
    job_ = Job::None;
    count(reason);
  }
  return done;
}

bool TableService::takeDumpSegment(DumpSegment& out) {
  if (!dump_ready_) return false;
  out = dump_seg_;
  dump_ready_ = false;
  return true;
}

AckReason TableService::handle(const TableCommand& cmd, double t_now_s, Compensator& comp,
                               uint8_t& detail) {
  AckReason reason = AckReason::Accepted;
  if (begin(cmd, t_now_s, comp, reason, detail)) return reason;
  for (int i = 0; i < kMaxSlicesPerTc; ++i) {
    if (runSlice(comp, reason, detail)) break;
  }
  dump_ready_ = false;
  return reason;
}

// UPL-003/004: segments in any order; a repeated octet must repeat its value (duplicates and
// overlaps with the same octets are harmless retransmissions, different octets are a conflict);
// the first segment fixes table id and image length until Abort or activation. The whole segment
// is compared (LoadCheck, kSliceOctets per cycle) before any octet is written (LoadCopy).
AckReason TableService::beginLoad(const TableCommand& cmd) {
  if (pending_) return AckReason::Busy;
  if (cmd.image_length < kTableHeaderSize + kTableCrcSize || cmd.image_length > kMaxValidTableImageSize) {
    return AckReason::OutOfBounds;
  }
  const size_t end = static_cast<size_t>(cmd.offset) + cmd.length;
  if (cmd.length == 0u || cmd.data == nullptr || end > cmd.image_length) return AckReason::OutOfBounds;
  if (state_ != BufferState::Empty) {
    if (cmd.table_id != table_id_) return AckReason::WrongTableId;
    if (cmd.image_length != image_length_) return AckReason::SegmentConflict;
  }
  load_data_ = cmd.data;
  load_offset_ = cmd.offset;
  pos_ = cmd.offset;
  end_ = static_cast<uint16_t>(end);
  if (state_ == BufferState::Empty) {  // nothing to compare with
    clear();
    table_id_ = cmd.table_id;
    image_length_ = cmd.image_length;
    state_ = BufferState::Loading;
    job_ = Job::LoadCopy;
  } else {
    job_ = Job::LoadCheck;
  }
  return AckReason::Accepted;
}

bool TableService::sliceLoad(AckReason& reason) {
  const size_t left = static_cast<size_t>(end_) - pos_;
  const size_t stop = left < kSliceOctets ? end_ : pos_ + kSliceOctets;
  const uint8_t* src = load_data_;  // src[i - off]: image octet i
  const size_t off = load_offset_;
  uint8_t* bitmap = loaded_;
  if (job_ == Job::LoadCheck) {
    unsigned differ = 0u;
    if (state_ != BufferState::Loading) {  // every octet is loaded: a plain comparison
      for (size_t i = pos_; i < stop; ++i) differ |= static_cast<unsigned>(buf_[i] ^ src[i - off]);
    } else {
      for (size_t i = pos_; i < stop; ++i) {
        const unsigned mask = bitmap[i >> 3];
        if (mask == 0u) {  // none of these 8 octets loaded: nothing to compare
          i |= 7u;
          continue;
        }
        if (((mask >> (i & 7u)) & 1u) != 0u) differ |= static_cast<unsigned>(buf_[i] ^ src[i - off]);
      }
    }
    if (differ != 0u) {
      reason = AckReason::SegmentConflict;  // nothing written
      return true;
    }
    pos_ = static_cast<uint16_t>(stop);
    if (pos_ < end_) return false;
    if (state_ != BufferState::Loading) {  // every octet already there, and equal
      reason = AckReason::Accepted;
      return true;
    }
    job_ = Job::LoadCopy;
    pos_ = load_offset_;
    return false;
  }
  for (size_t i = pos_; i < stop; ++i) {
    const size_t g = i >> 3;
    const unsigned mask = bitmap[g];
    if (mask == 0xFFu) {  // all 8 loaded
      i |= 7u;
      continue;
    }
    if (mask == 0u && (i & 7u) == 0u && i + 8u <= stop) {  // a whole group of octets not loaded yet
      for (size_t k = 0; k < 8u; ++k) buf_[i + k] = src[i + k - off];
      bitmap[g] = 0xFFu;
      bytes_loaded_ = static_cast<uint16_t>(bytes_loaded_ + 8u);
      i += 7u;
      continue;
    }
    const unsigned bit = 1u << (i & 7u);
    if ((mask & bit) == 0u) {
      buf_[i] = src[i - off];
      bitmap[g] = static_cast<uint8_t>(mask | bit);
      ++bytes_loaded_;
    }
  }
  pos_ = static_cast<uint16_t>(stop);
  if (pos_ < end_) return false;
  if (state_ == BufferState::Loading && bytes_loaded_ == image_length_) {
    state_ = BufferState::Complete;
    postEvent(TableEventId::Loaded, 0, table_id_, image_length_);
  }
  reason = AckReason::Accepted;
  return true;
}

// UPL-005: the table checker decides (one step per cycle, decoding into the standby); its status
// is the detail. Then the standby is sealed by its CRC-32 (kSliceOctets per cycle).
AckReason TableService::beginValidate(const TableCommand& cmd, Compensator& comp) {
  if (state_ == BufferState::Empty) return AckReason::BufferEmpty;
  if (cmd.table_id != table_id_) return AckReason::WrongTableId;
  if (pending_) return AckReason::Busy;
  if (state_ == BufferState::Loading) return AckReason::Incomplete;
  state_ = BufferState::Complete;  // not validated while the checks run
  checker_.start(buf_, image_length_, &comp.standbyTable());
  job_ = Job::Validate;
  return AckReason::Accepted;
}

bool TableService::sliceValidate(const Compensator& comp, AckReason& reason, uint8_t& detail) {
  if (job_ == Job::Validate) {
    if (!checker_.step()) return false;
    const TableStatus st = checker_.status();
    last_table_status_ = static_cast<uint8_t>(st);
    if (st != TableStatus::Ok) {
      state_ = BufferState::Failed;
      detail = static_cast<uint8_t>(st);
      postEvent(TableEventId::ValidationFailed, detail, table_id_, 0);
      reason = AckReason::ValidationFailed;
      return true;
    }
    if (checker_.tableId() != table_id_) {  // the image's own id must be the one commanded
      state_ = BufferState::Failed;
      postEvent(TableEventId::ValidationFailed, 0, table_id_, checker_.tableId());
      reason = AckReason::WrongTableId;
      return true;
    }
    job_ = Job::ValidateSeal;
    pos_ = 0;
    seal_reg_ = kCrc32Init;
    return false;
  }
  constexpr size_t kStandbyOctets = sizeof(CoefficientTable);
  const size_t n = kStandbyOctets - pos_ < kSliceOctets ? kStandbyOctets - pos_ : kSliceOctets;
  seal_reg_ = crc32Update(seal_reg_, reinterpret_cast<const uint8_t*>(&comp.standbyTable()) + pos_, n);
  pos_ = static_cast<uint16_t>(pos_ + n);
  if (pos_ < kStandbyOctets) return false;
  standby_crc_ = crc32Final(seal_reg_);
  validated_crc_ = checker_.imageCrc();
  state_ = BufferState::Validated;
  postEvent(TableEventId::ValidatedOk, 0, table_id_, validated_crc_);
  reason = AckReason::Accepted;
  return true;
}

// One slice of a verification pass over the raw image, then the standby's octets: true at the
// pass's end, clean when both CRC-32 equal those sealed at validation.
bool TableService::verifySlice(const Compensator& comp, bool& clean) {
  constexpr size_t kStandbyOctets = sizeof(CoefficientTable);
  const size_t length = image_length_;
  if (verify_pos_ < length) {
    const size_t n = length - verify_pos_ < kSliceOctets ? length - verify_pos_ : kSliceOctets;
    verify_reg_ = crc32Update(verify_reg_, buf_ + verify_pos_, n);
    verify_pos_ = static_cast<uint16_t>(verify_pos_ + n);
    if (verify_pos_ == length) {
      verify_raw_ok_ = crc32Final(verify_reg_) == validated_crc_;
      verify_reg_ = kCrc32Init;
    }
    return false;
  }
  const size_t off = verify_pos_ - length;
  const size_t n = kStandbyOctets - off < kSliceOctets ? kStandbyOctets - off : kSliceOctets;
  verify_reg_ = crc32Update(verify_reg_, reinterpret_cast<const uint8_t*>(&comp.standbyTable()) + off, n);
  verify_pos_ = static_cast<uint16_t>(verify_pos_ + n);
  if (off + n < kStandbyOctets) return false;
  clean = verify_raw_ok_ && crc32Final(verify_reg_) == standby_crc_;
  resetVerification();
  return true;
}

// UPL-006/007: only a validated, unmodified, complete buffer may be scheduled. The re-check is a
// verification pass (image and standby, kSliceOctets per cycle); the mode and time are checked
// after it, against the epoch the TC began at (the refusal order of the ICD).
AckReason TableService::beginActivate(const TableCommand& cmd, double t_now_s, uint8_t& detail) {
  if (state_ == BufferState::Empty) return AckReason::BufferEmpty;
  if (cmd.table_id != table_id_) return AckReason::WrongTableId;
  if (pending_) return AckReason::Busy;
  if (state_ == BufferState::Loading) return AckReason::Incomplete;
  if (state_ != BufferState::Validated) {
    detail = last_table_status_;
    return AckReason::NotValidated;
  }
  act_mode_ = cmd.activation;
  act_at_s_ = cmd.activate_at_gps_s;
  act_now_s_ = t_now_s;
  resetVerification();
  job_ = Job::ActivateVerify;
  return AckReason::Accepted;
}

bool TableService::sliceActivate(const Compensator& comp, AckReason& reason) {
  bool clean = false;
  if (!verifySlice(comp, clean)) return false;
  if (!clean) {
    reason = AckReason::ModifiedAfterValidation;
    return true;
  }
  if (act_mode_ == ActivationMode::AtTime) {
    if (!(act_at_s_ >= act_now_s_)) {  // NaN refused too
      reason = AckReason::TimeInPast;
      return true;
    }
  } else if (act_mode_ != ActivationMode::NextCycle) {
    reason = AckReason::BadArgument;
    return true;
  }
  pending_ = true;
  verified_ = false;  // the switch waits for a clean pass after this acknowledgement
  pending_mode_ = act_mode_;
  pending_at_s_ = act_mode_ == ActivationMode::AtTime ? act_at_s_ : 0.0;
  resetVerification();
  reason = AckReason::Accepted;
  return true;
}

AckReason TableService::beginAbort(const TableCommand& cmd) {
  if (state_ == BufferState::Empty) return AckReason::BufferEmpty;
  if (cmd.table_id != table_id_ && cmd.table_id != 0u) return AckReason::WrongTableId;
  const uint16_t id = table_id_;
  clear();
  postEvent(TableEventId::Aborted, 0, id, 0);
  return AckReason::Accepted;
}

// DUMP: the active table re-encoded (TBL-001: bit for bit) into the idle inactive buffer, one
// header / axis / CRC slice per cycle, or the inactive buffer as it is; then one segment per cycle.
AckReason TableService::beginDump(const TableCommand& cmd, const Compensator& comp) {
  if (cmd.dump_segment_bytes < kMinDumpSegmentBytes) return AckReason::BadArgument;
  seg_bytes_ = cmd.dump_segment_bytes < kMaxDumpSegmentBytes ? cmd.dump_segment_bytes : kMaxDumpSegmentBytes;
  dump_which_ = cmd.dump_which;
  pos_ = 0;
  if (cmd.dump_which == DumpWhich::Active) {
    if (!comp.hasTable()) return AckReason::BufferEmpty;
    if (scratch() == nullptr) return AckReason::Busy;
    const size_t n = encoder_.start(comp.table(), buf_, sizeof buf_);
    if (n == 0u) return AckReason::BufferEmpty;  // not an installable table: cannot happen
    job_id_ = comp.table().table_id;
    end_ = static_cast<uint16_t>(n);
    image_length_ = 0;  // the buffer no longer holds the last activated image
    job_ = Job::DumpEncode;
    return AckReason::Accepted;
  }
  if (cmd.dump_which != DumpWhich::Inactive) return AckReason::BadArgument;
  if (state_ == BufferState::Empty) return AckReason::BufferEmpty;
  if (state_ == BufferState::Loading) return AckReason::Incomplete;
  job_id_ = table_id_;
  end_ = image_length_;
  job_ = Job::DumpSend;
  return AckReason::Accepted;
}

bool TableService::sliceDump(AckReason& reason) {
  if (job_ == Job::DumpEncode) {
    if (encoder_.step()) job_ = Job::DumpSend;
    return false;
  }
  const unsigned left = static_cast<unsigned>(end_) - pos_;
  const uint16_t n = static_cast<uint16_t>(left < seg_bytes_ ? left : seg_bytes_);
  dump_seg_ = DumpSegment{buf_ + pos_, job_id_, end_, pos_, n, dump_which_};
  dump_ready_ = true;
  pos_ = static_cast<uint16_t>(pos_ + n);
  if (pos_ < end_) return false;
  reason = AckReason::Accepted;  // acknowledged with the last segment
  return true;
}

bool TableService::cycleBoundary(double t_s, Compensator& comp) {
  bool activated = false;
  if (pending_ && verified_ && (pending_mode_ == ActivationMode::NextCycle || t_s >= pending_at_s_)) {
    pending_ = false;
    const uint16_t id = table_id_;
    const TableStatus st = comp.activateStandby();  // bounded: an index switch and the set plan
    if (st == TableStatus::Ok) {
      const size_t length = image_length_;
      clear();
      image_length_ = static_cast<uint16_t>(length);  // the image stays readable for the store
      activated = true;
      expired_reported_ = false;
      postEvent(TableEventId::Activated, 0, id, 0);
    } else {
      state_ = BufferState::Failed;
      verified_ = false;
      postEvent(TableEventId::ActivationFailed, static_cast<uint8_t>(st), id, 0);
    }
  }
  // UPL-009: expiry is reported once per active table (the Compensator stops applying it).
  if (comp.hasTable() && !(t_s < static_cast<double>(comp.table().valid_until_gps_s))) {
    if (!expired_reported_ || expired_reported_id_ != comp.table().table_id) {
      expired_reported_ = true;
      expired_reported_id_ = comp.table().table_id;
      postEvent(TableEventId::Expired, 0, comp.table().table_id, comp.table().valid_until_gps_s);
    }
  }
  return activated;
}

TableServiceStatus TableService::status(const Compensator& comp) const {
  TableServiceStatus s{};
  s.has_active = comp.hasTable();
  s.active_table_id = s.has_active ? comp.table().table_id : 0u;
  s.active_expired = s.has_active && expired_reported_ && expired_reported_id_ == s.active_table_id;
  s.buffer_state = state_;
  s.inactive_table_id = state_ == BufferState::Empty ? 0u : table_id_;
  s.inactive_image_length = state_ == BufferState::Empty ? 0u : image_length_;
  s.inactive_bytes_loaded = bytes_loaded_;
  s.activation_pending = pending_;
  s.pending_mode = pending_mode_;
  s.pending_at_gps_s = pending_ ? pending_at_s_ : 0.0;
  s.store_status = store_status_;
  s.store_sequence = store_sequence_;
  s.tc_accepted = tc_accepted_;
  s.tc_rejected = tc_rejected_;
  s.last_table_status = last_table_status_;
  return s;
}

const char* ackReasonName(AckReason r) {
  static const char* const kNames[] = {"accepted",       "invalid_packet",     "unknown_command",
                                       "bad_argument",   "wrong_table_id",     "out_of_bounds",
                                       "segment_conflict", "incomplete",       "validation_failed",
                                       "not_validated",  "modified_after_validation",
                                       "buffer_empty",   "busy",               "time_in_past"};
  static_assert(sizeof kNames / sizeof kNames[0] == static_cast<size_t>(AckReason::kCount), "names");
  const auto i = static_cast<size_t>(r);
  return i < static_cast<size_t>(AckReason::kCount) ? kNames[i] : "unknown";
}

const char* tableEventName(TableEventId e) {
  static const char* const kNames[] = {"unknown",   "loaded",        "validated_ok",
                                       "validation_failed", "activated", "aborted",
                                       "expired",   "store_restored", "store_corrupt",
                                       "store_write_failed", "activation_failed"};
  const auto i = static_cast<size_t>(e);
  return i < sizeof kNames / sizeof kNames[0] ? kNames[i] : "unknown";
}

}  // namespace lfe

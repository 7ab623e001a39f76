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
      last_table_status_(0),
      pending_(false),
      pending_mode_(ActivationMode::NextCycle),
      pending_at_s_(0.0),
      expired_reported_id_(0),
      expired_reported_(false),
      store_status_(0),
      store_sequence_(0),
      tc_accepted_(0),
      tc_rejected_(0),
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
  pending_ = false;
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

AckReason TableService::handle(const TableCommand& cmd, double t_now_s, const Compensator& comp,
                               uint8_t& detail) {
  detail = 0;
  AckReason r = AckReason::UnknownCommand;
  switch (cmd.code) {
    case TcCode::Load: r = load(cmd); break;
    case TcCode::Validate: r = validate(cmd, detail); break;
    case TcCode::Activate: r = activate(cmd, t_now_s, detail); break;
    case TcCode::Abort: r = abort(cmd); break;
    case TcCode::Dump: r = dump(cmd, comp); break;
    case TcCode::Status: r = AckReason::Accepted; break;
  }
  if (r == AckReason::Accepted) {
    ++tc_accepted_;
  } else {
    ++tc_rejected_;
  }
  return r;
}

// UPL-003/004: segments in any order; a repeated octet must repeat its value (duplicates and
// overlaps with the same octets are harmless retransmissions, different octets are a conflict);
// the first segment fixes table id and image length until Abort or activation.
AckReason TableService::load(const TableCommand& cmd) {
  if (pending_) return AckReason::Busy;
  if (cmd.image_length < kTableHeaderSize + kTableCrcSize || cmd.image_length > kMaxTableImageSize) {
    return AckReason::OutOfBounds;
  }
  const size_t end = static_cast<size_t>(cmd.offset) + cmd.length;
  if (cmd.length == 0u || cmd.data == nullptr || end > cmd.image_length) return AckReason::OutOfBounds;
  if (state_ != BufferState::Empty) {
    if (cmd.table_id != table_id_) return AckReason::WrongTableId;
    if (cmd.image_length != image_length_) return AckReason::SegmentConflict;
  }
  for (size_t i = cmd.offset; i < end; ++i) {  // check the whole segment before writing any octet
    if (state_ != BufferState::Empty && loaded(i) && buf_[i] != cmd.data[i - cmd.offset]) {
      return AckReason::SegmentConflict;
    }
  }
  if (state_ == BufferState::Empty) {
    clear();
    table_id_ = cmd.table_id;
    image_length_ = cmd.image_length;
    state_ = BufferState::Loading;
  }
  for (size_t i = cmd.offset; i < end; ++i) {
    if (!loaded(i)) {
      buf_[i] = cmd.data[i - cmd.offset];
      loaded_[i >> 3] = static_cast<uint8_t>(loaded_[i >> 3] | (1u << (i & 7u)));
      ++bytes_loaded_;
    }
  }
  if (state_ == BufferState::Loading && bytes_loaded_ == image_length_) {
    state_ = BufferState::Complete;
    postEvent(TableEventId::Loaded, 0, table_id_, image_length_);
  }
  return AckReason::Accepted;
}

// UPL-005: the table decoder/validator decides; its status is the detail.
AckReason TableService::validate(const TableCommand& cmd, uint8_t& detail) {
  if (state_ == BufferState::Empty) return AckReason::BufferEmpty;
  if (cmd.table_id != table_id_) return AckReason::WrongTableId;
  if (pending_) return AckReason::Busy;
  if (state_ == BufferState::Loading) return AckReason::Incomplete;
  uint16_t image_id = 0;  // check-only: no decoded copy on the stack (the switch decodes)
  const TableStatus st = validateTable(buf_, image_length_, &image_id);
  last_table_status_ = static_cast<uint8_t>(st);
  if (st != TableStatus::Ok) {
    state_ = BufferState::Failed;
    detail = static_cast<uint8_t>(st);
    postEvent(TableEventId::ValidationFailed, detail, table_id_, 0);
    return AckReason::ValidationFailed;
  }
  if (image_id != table_id_) {  // the image's own id must be the one commanded
    state_ = BufferState::Failed;
    postEvent(TableEventId::ValidationFailed, 0, table_id_, image_id);
    return AckReason::WrongTableId;
  }
  validated_crc_ = crc32(buf_, image_length_);
  state_ = BufferState::Validated;
  postEvent(TableEventId::ValidatedOk, 0, table_id_, validated_crc_);
  return AckReason::Accepted;
}

// UPL-006/007: only a validated, unmodified, complete buffer may be scheduled.
AckReason TableService::activate(const TableCommand& cmd, double t_now_s, uint8_t& detail) {
  if (state_ == BufferState::Empty) return AckReason::BufferEmpty;
  if (cmd.table_id != table_id_) return AckReason::WrongTableId;
  if (pending_) return AckReason::Busy;
  if (state_ == BufferState::Loading) return AckReason::Incomplete;
  if (state_ != BufferState::Validated) {
    detail = last_table_status_;
    return AckReason::NotValidated;
  }
  if (crc32(buf_, image_length_) != validated_crc_) return AckReason::ModifiedAfterValidation;
  if (cmd.activation == ActivationMode::AtTime) {
    if (!(cmd.activate_at_gps_s >= t_now_s)) return AckReason::TimeInPast;  // NaN refused too
  } else if (cmd.activation != ActivationMode::NextCycle) {
    return AckReason::BadArgument;
  }
  pending_ = true;
  pending_mode_ = cmd.activation;
  pending_at_s_ = cmd.activation == ActivationMode::AtTime ? cmd.activate_at_gps_s : 0.0;
  return AckReason::Accepted;
}

AckReason TableService::abort(const TableCommand& cmd) {
  if (state_ == BufferState::Empty) return AckReason::BufferEmpty;
  if (cmd.table_id != table_id_ && cmd.table_id != 0u) return AckReason::WrongTableId;
  const uint16_t id = table_id_;
  clear();
  postEvent(TableEventId::Aborted, 0, id, 0);
  return AckReason::Accepted;
}

AckReason TableService::dump(const TableCommand& cmd, const Compensator& comp) {
  if (cmd.dump_segment_bytes < kMinDumpSegmentBytes) return AckReason::BadArgument;
  if (cmd.dump_which == DumpWhich::Active) {
    if (!comp.hasTable()) return AckReason::BufferEmpty;
    // The active image is re-encoded (TBL-001: bit for bit) into the idle inactive buffer.
    return scratch() != nullptr ? AckReason::Accepted : AckReason::Busy;
  }
  if (cmd.dump_which != DumpWhich::Inactive) return AckReason::BadArgument;
  if (state_ == BufferState::Empty) return AckReason::BufferEmpty;
  return state_ == BufferState::Loading ? AckReason::Incomplete : AckReason::Accepted;
}

bool TableService::cycleBoundary(double t_s, Compensator& comp) {
  bool activated = false;
  if (pending_ && (pending_mode_ == ActivationMode::NextCycle || t_s >= pending_at_s_)) {
    pending_ = false;
    const uint16_t id = table_id_;
    if (crc32(buf_, image_length_) != validated_crc_) {  // upset while pending
      state_ = BufferState::Failed;
      postEvent(TableEventId::ActivationFailed, static_cast<uint8_t>(TableStatus::BadCrc), id, 0);
    } else {
      const TableStatus st = comp.installTable(buf_, image_length_);
      if (st == TableStatus::Ok) {
        const size_t length = image_length_;
        clear();
        image_length_ = static_cast<uint16_t>(length);  // the image stays readable for the store
        activated = true;
        expired_reported_ = false;
        postEvent(TableEventId::Activated, 0, id, 0);
      } else {
        state_ = BufferState::Failed;
        postEvent(TableEventId::ActivationFailed, static_cast<uint8_t>(st), id, 0);
      }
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

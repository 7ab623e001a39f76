#include "runner/cycle_runner.hpp"

#include "codec/packets.hpp"
#include "codec/space_packet.hpp"
#include "common/portability.hpp"

namespace lfe::hal {
namespace {

// Which counter a refused star-bus packet belongs to: the head its APID names, if it names one.
Source starSourceOf(const uint8_t* buf, size_t len) {
  PacketInfo info{};
  if (peekPacket(buf, len, info)) {
    if (info.apid == kApidStarA) return Source::HeadA;
    if (info.apid == kApidStarB) return Source::HeadB;
    if (info.apid == kApidStarC) return Source::HeadC;
  }
  return Source::Unknown;
}

// The next sequence count of an APID's counter (14 bits, wraps).
uint16_t nextSeq(uint16_t& seq) {
  const uint16_t s = seq;
  seq = static_cast<uint16_t>((seq + 1u) & kSeqCountMask);
  return s;
}

}  // namespace

CycleRunner::CycleRunner(Compensator& compensator, StarSensorPort& star, GpsPort& gps,
                         TelemetrySink& tm, uint32_t diagnostics_every_n_cycles)
    : compensator_(compensator),
      star_(star),
      gps_(gps),
      tm_(tm),
      diag_every_(diagnostics_every_n_cycles),
      cycle_(0),
      att_seq_(0),
      diag_seq_(0),
      service_(nullptr),
      tc_(nullptr),
      store_(nullptr),
      ack_seq_(0),
      event_seq_(0),
      status_seq_(0),
      dump_seq_(0),
      counters_(),
      tc_held_(false),
      tc_code_(0),
      tc_seq_(0),
      tc_buf_() {}

// One port's drain, bounded per cycle. handle(buf, len) decodes and hands the packet on.
// The buffer is on the stack (kMaxMissionPacketBytes: the largest star / GPS packet is smaller; a
// longer one arrives truncated and its decoder refuses it), so the runner's static state holds
// only the TC in progress.
template <typename Port, typename Handle>
void CycleRunner::drain(Port& port, Handle handle) {
  uint8_t buf[kMaxPacketBytes];
  for (int i = 0; i < kMaxPacketsPerPort; ++i) {
    size_t len = 0;
    const PortStatus st = port.receive(buf, sizeof buf, len);
    len = len < sizeof buf ? len : sizeof buf;  // a driver must not claim more than it had room for
    if (st == PortStatus::Empty) {
      return;
    }
    if (st == PortStatus::Error) {
      ++counters_.port_errors;
      return;
    }
    handle(buf, len);
  }
  ++counters_.drain_limit_hits;
}

void CycleRunner::drainStar() {
  drain(star_, [this](const uint8_t* buf, size_t len) {
    StarSample sample{};
    const Reject r = decodeStarSample(buf, len, sample);
    if (r == Reject::None) {
      (void)compensator_.ingestStar(sample);
    } else {
      compensator_.countRejected(starSourceOf(buf, len), r);
    }
  });
}

void CycleRunner::drainGps() {
  drain(gps_, [this](const uint8_t* buf, size_t len) {
    GpsFix fix{};
    const Reject r = decodeGpsFix(buf, len, fix);
    if (r == Reject::None) {
      (void)compensator_.ingestGps(fix);
    } else {
      compensator_.countRejected(Source::Gps, r);
    }
  });
}

void CycleRunner::sendTm(const CycleOutput& out) {
  uint8_t pkt[kMaxMissionPacketBytes];
  AttitudeTm att{};
  att.seq_count = nextSeq(att_seq_);
  att.t_s = out.t_s;
  att.q_j2000_from_cam = out.q_j2000_from_cam;
  att.mode = static_cast<uint8_t>(out.mode);
  att.flags = out.flags;
  att.table_id = out.table_id;
  att.phase_rad = out.phase_rad;
  send(pkt, encodeAttitudeTm(att, pkt, sizeof pkt));

  if (diag_every_ == 0u || (cycle_ % diag_every_) != 0u) {
    return;
  }
  DiagnosticsTm diag{};
  diag.seq_count = nextSeq(diag_seq_);
  diag.t_s = out.t_s;
  diag.mode = static_cast<uint8_t>(out.mode);
  diag.iba_valid_mask = out.iba_valid_mask;
  for (int i = 0; i < 3; ++i) {
    diag.iba_deviation_rad[i] = out.iba_deviation_rad[i];
    diag.internal_correction_rad[i] = out.internal_correction_rad[i];
    diag.external_correction_rad[i] = out.external_correction_rad[i];
  }
  const CompensatorCounters& c = compensator_.counters();
  for (int s = 0; s < kDiagAcceptedSlots; ++s) {
    diag.accepted[s] = c.accepted[s];
  }
  for (int r = 1; r < kRejectCount; ++r) {
    uint32_t sum = 0;
    for (int s = 0; s < kSourceCount; ++s) {
      sum += c.rejected[s][r];
    }
    diag.rejected[r] = sum;
  }
  send(pkt, encodeDiagnosticsTm(diag, pkt, sizeof pkt));
}

void CycleRunner::send(const uint8_t* packet, size_t length) {
  if (length == 0u) {
    ++counters_.tm_encode_errors;  // e.g. an epoch the CUC cannot carry: nothing to send
    return;
  }
  const PortStatus st = tm_.send(packet, length);
  counters_.tm_sent += st == PortStatus::Ok ? 1u : 0u;
  counters_.tm_retry += st == PortStatus::Retry ? 1u : 0u;
  counters_.tm_errors += st == PortStatus::Error ? 1u : 0u;
}

void CycleRunner::attachTableService(TableService& service, TelecommandPort& tc, TableStore* store) {
  service_ = &service;
  tc_ = &tc;
  store_ = store;
}

void CycleRunner::acknowledge(double t_s, uint16_t seq, uint8_t code, AckReason reason, uint8_t detail) {
  AckTm ack{};
  ack.tc_seq_count = seq;
  ack.command = code;
  ack.reason = static_cast<uint8_t>(reason);
  ack.detail = detail;
  uint8_t pkt[kAckTmBytes];
  ack.seq_count = nextSeq(ack_seq_);
  ack.t_s = t_s;
  send(pkt, encodeAckTm(ack, pkt, sizeof pkt));
  if (reason == AckReason::Accepted && code == static_cast<uint8_t>(TcCode::Status)) {
    StatusTm st{nextSeq(status_seq_), t_s, service_->status(compensator_)};
    uint8_t sp[kStatusTmBytes];
    send(sp, encodeStatusTm(st, sp, sizeof sp));
  }
}

// One new TC in tc_buf_[0, len): decode, begin it in the service; acknowledged now if it completed
// at once (refusals, ABORT, STATUS), else held until runSlice completes it (UPL-001/002).
void CycleRunner::takeTelecommand(double t_s, size_t len) {
  ++counters_.tc_received;
  TableCommand cmd{};
  const Reject r = decodeTableCommand(tc_buf_, len, cmd);
  if (r != Reject::None) {
    PrimaryHeader header{};
    const uint16_t seq = parsePrimaryHeader(tc_buf_, len, header) ? header.seq_count : 0u;
    const uint8_t code = len > tc_offset::kCode ? tc_buf_[tc_offset::kCode] : 0u;
    service_->countInvalidPacket();
    acknowledge(t_s, seq, code, AckReason::InvalidPacket, static_cast<uint8_t>(r));
    return;
  }
  AckReason reason = AckReason::Accepted;
  uint8_t detail = 0;
  tc_seq_ = cmd.seq_count;
  tc_code_ = static_cast<uint8_t>(cmd.code);
  if (service_->begin(cmd, t_s, compensator_, reason, detail)) {
    acknowledge(t_s, tc_seq_, tc_code_, reason, detail);
  } else {
    tc_held_ = true;  // cmd.data points into tc_buf_: kept until the acknowledgement
  }
}

// One dump TM segment (at most TableService::kMaxDumpSegmentBytes: fits a mission-size packet).
void CycleRunner::sendDumpSegment(double t_s, const DumpSegment& seg) {
  static_assert(kDumpOverheadBytes + TableService::kMaxDumpSegmentBytes <= kMaxMissionPacketBytes,
                "a dump TM fits the stack buffer");
  DumpTm d{};
  d.seq_count = nextSeq(dump_seq_);
  d.t_s = t_s;
  d.which = static_cast<uint8_t>(seg.which);
  d.table_id = seg.table_id;
  d.image_length = seg.image_length;
  d.offset = seg.offset;
  d.length = seg.length;
  d.data = seg.data;
  uint8_t pkt[kMaxMissionPacketBytes];
  send(pkt, encodeDumpTm(d, pkt, sizeof pkt));
}

void CycleRunner::sendEvents(double t_s) {
  TableEvent events[TableService::kMaxEvents];
  const int n = service_->takeEvents(events, TableService::kMaxEvents);
  for (int i = 0; i < n; ++i) {
    EventTm e{nextSeq(event_seq_), t_s, events[i]};
    uint8_t pkt[kEventTmBytes];
    send(pkt, encodeEventTm(e, pkt, sizeof pkt));
  }
}

void CycleRunner::serviceTelecommands(double t_s) {
  // The switch first: a table activated here is the one this cycle's step applies (UPL-006).
  if (service_->cycleBoundary(t_s, compensator_) && store_ != nullptr) {
    (void)store_->save(service_->image(), service_->imageLength(), compensator_.table().table_id,
                       *service_);
  }
  // One slice of the TC in progress (or of the pending activation's verification).
  const bool had_tc = service_->tcInProgress();
  AckReason reason = AckReason::Accepted;
  uint8_t detail = 0;
  const bool completed = service_->runSlice(compensator_, reason, detail);
  DumpSegment seg{};
  if (service_->takeDumpSegment(seg)) sendDumpSegment(t_s, seg);
  if (completed && tc_held_) {
    tc_held_ = false;
    acknowledge(t_s, tc_seq_, tc_code_, reason, detail);
  }
  // A new TC only in a cycle that worked on none: one slice or one new TC per cycle.
  if (!had_tc && !tc_held_) {
    for (int i = 0; i < kMaxTcPerCycle; ++i) {
      size_t len = 0;
      const PortStatus st = tc_->receive(tc_buf_, sizeof tc_buf_, len);
      len = len < sizeof tc_buf_ ? len : sizeof tc_buf_;
      if (st == PortStatus::Empty) break;
      if (st == PortStatus::Error) {
        ++counters_.port_errors;
        break;
      }
      takeTelecommand(t_s, len);
    }
  }
  sendEvents(t_s);
}

void CycleRunner::runCycle(double t_s, CycleOutput& out) {
  if (service_ != nullptr) serviceTelecommands(t_s);
  drainGps();  // GPS first: the phase of this cycle may come from a fix that just arrived
  drainStar();
  compensator_.step(t_s, out);
  sendTm(out);
  ++cycle_;
}

}  // namespace lfe::hal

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
      buf_() {}

// One port's drain, bounded per cycle. handle(buf, len) decodes and hands the packet on.
template <typename Port, typename Handle>
void CycleRunner::drain(Port& port, Handle handle) {
  for (int i = 0; i < kMaxPacketsPerPort; ++i) {
    size_t len = 0;
    const PortStatus st = port.receive(buf_, sizeof buf_, len);
    len = len < sizeof buf_ ? len : sizeof buf_;  // a driver must not claim more than it had room for
    if (st == PortStatus::Empty) {
      return;
    }
    if (st == PortStatus::Error) {
      ++counters_.port_errors;
      return;
    }
    handle(buf_, len);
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
  att.seq_count = att_seq_;
  att.t_s = out.t_s;
  att.q_j2000_from_cam = out.q_j2000_from_cam;
  att.mode = static_cast<uint8_t>(out.mode);
  att.flags = out.flags;
  att.table_id = out.table_id;
  att.phase_rad = out.phase_rad;
  att_seq_ = static_cast<uint16_t>((att_seq_ + 1u) & kSeqCountMask);
  send(pkt, encodeAttitudeTm(att, pkt, sizeof pkt));

  if (diag_every_ == 0u || (cycle_ % diag_every_) != 0u) {
    return;
  }
  DiagnosticsTm diag{};
  diag.seq_count = diag_seq_;
  diag_seq_ = static_cast<uint16_t>((diag_seq_ + 1u) & kSeqCountMask);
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
  const SendStatus st = tm_.send(packet, length);
  counters_.tm_sent += st == SendStatus::SendOk ? 1u : 0u;
  counters_.tm_retry += st == SendStatus::Retry ? 1u : 0u;
  counters_.tm_errors += st == SendStatus::Error ? 1u : 0u;
}

void CycleRunner::attachTableService(TableService& service, TelecommandPort& tc, TableStore* store) {
  service_ = &service;
  tc_ = &tc;
  store_ = store;
}

// One TC in buf_[0, len): decode, hand to the service, acknowledge (UPL-001/002).
void CycleRunner::handleTelecommand(double t_s, size_t len) {
  ++counters_.tc_received;
  TableCommand cmd{};
  AckTm ack{};
  const Reject r = decodeTableCommand(buf_, len, cmd);
  if (r != Reject::None) {
    PrimaryHeader header{};
    ack.tc_seq_count = parsePrimaryHeader(buf_, len, header) ? header.seq_count : 0u;
    ack.command = len > tc_offset::kCode ? buf_[tc_offset::kCode] : 0u;
    ack.reason = static_cast<uint8_t>(AckReason::InvalidPacket);
    ack.detail = static_cast<uint8_t>(r);
    service_->countInvalidPacket();
  } else {
    uint8_t detail = 0;
    ack.tc_seq_count = cmd.seq_count;
    ack.command = static_cast<uint8_t>(cmd.code);
    ack.reason = static_cast<uint8_t>(service_->handle(cmd, t_s, compensator_, detail));
    ack.detail = detail;
  }
  uint8_t pkt[kAckTmBytes];
  ack.seq_count = nextSeq(ack_seq_);
  ack.t_s = t_s;
  send(pkt, encodeAckTm(ack, pkt, sizeof pkt));
  if (ack.reason != static_cast<uint8_t>(AckReason::Accepted)) return;
  if (cmd.code == TcCode::Dump) {
    sendDump(t_s, cmd);
  } else if (cmd.code == TcCode::Status) {
    StatusTm st{nextSeq(status_seq_), t_s, service_->status(compensator_)};
    uint8_t sp[kStatusTmBytes];
    send(sp, encodeStatusTm(st, sp, sizeof sp));
  }
}

// The image as dump TM segments (the active one re-encoded into the idle inactive buffer:
// TBL-001 makes it the uplinked image bit for bit).
void CycleRunner::sendDump(double t_s, const TableCommand& cmd) {
  const uint8_t* image = service_->image();
  size_t length = service_->imageLength();
  uint16_t id = service_->status(compensator_).inactive_table_id;
  if (cmd.dump_which == DumpWhich::Active) {
    uint8_t* scratch = service_->scratch();
    length = scratch != nullptr ? encodeTable(compensator_.table(), scratch, kMaxTableImageSize) : 0u;
    image = scratch;
    id = compensator_.table().table_id;
  }
  const size_t seg = cmd.dump_segment_bytes < kMaxLoadSegmentBytes ? cmd.dump_segment_bytes
                                                                  : kMaxLoadSegmentBytes;
  for (size_t off = 0; off < length; off += seg) {  // <= ceil(1700 / 64) = 27 segments
    DumpTm d{};
    d.seq_count = nextSeq(dump_seq_);
    d.t_s = t_s;
    d.which = static_cast<uint8_t>(cmd.dump_which);
    d.table_id = id;
    d.image_length = static_cast<uint16_t>(length);
    d.offset = static_cast<uint16_t>(off);
    d.length = static_cast<uint16_t>(length - off < seg ? length - off : seg);
    d.data = image + off;
    send(buf_, encodeDumpTm(d, buf_, sizeof buf_));
  }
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
  for (int i = 0; i < kMaxTcPerCycle; ++i) {
    size_t len = 0;
    const PortStatus st = tc_->receive(buf_, sizeof buf_, len);
    len = len < sizeof buf_ ? len : sizeof buf_;
    if (st == PortStatus::Empty) break;
    if (st == PortStatus::Error) {
      ++counters_.port_errors;
      break;
    }
    handleTelecommand(t_s, len);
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

#include "runner/cycle_runner.hpp"

#include "codec/packets.hpp"
#include "codec/space_packet.hpp"
#include "common/poison.hpp"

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

void CycleRunner::runCycle(double t_s, CycleOutput& out) {
  drainGps();  // GPS first: the phase of this cycle may come from a fix that just arrived
  drainStar();
  compensator_.step(t_s, out);
  sendTm(out);
  ++cycle_;
}

}  // namespace lfe::hal

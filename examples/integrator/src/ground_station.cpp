#include "ground_station.hpp"

#include <cmath>

#include "codec/space_packet.hpp"
#include "math/trig.hpp"

namespace integrator {
namespace {

constexpr double kArcsec_rad = lfe::math::kPi / 648000.0;

void setAxis(lfe::AxisCoefficients& axis, double a0, double a1, double b1, double a2, double b2) {
  axis = lfe::AxisCoefficients{};
  axis.a0_arcsec = lfe::toCoefficient(a0);
  axis.a_arcsec[0] = lfe::toCoefficient(a1);
  axis.b_arcsec[0] = lfe::toCoefficient(b1);
  axis.a_arcsec[1] = lfe::toCoefficient(a2);
  axis.b_arcsec[1] = lfe::toCoefficient(b2);
}

double evaluate(const lfe::AxisCoefficients& axis, int harmonics, double u_rad) {
  double v = static_cast<double>(axis.a0_arcsec);
  for (int n = 1; n <= harmonics; ++n) {
    const SinCos h = sinCos(n * u_rad);
    v += static_cast<double>(axis.a_arcsec[n - 1]) * h.c + static_cast<double>(axis.b_arcsec[n - 1]) * h.s;
  }
  return v * kArcsec_rad;
}

bool queue(const lfe::TableCommand& cmd, UplinkLink& uplink) {
  uint8_t packet[lfe::hal::kMaxTcBytes];
  const size_t n = lfe::hal::encodeTableCommand(cmd, packet, sizeof packet);
  return n > 0 && uplink.push(packet, n);
}

}  // namespace

lfe::CoefficientTable exampleTable() {
  lfe::CoefficientTable t{};
  t.table_id = kTableId;
  t.created_gps_s = static_cast<uint32_t>(kStartGps_s) - 3600u;
  t.valid_from_gps_s = static_cast<uint32_t>(kStartGps_s) - 60u;
  t.valid_until_gps_s = static_cast<uint32_t>(kStartGps_s) + 86400u;
  t.reference = lfe::Pair::BC;
  t.phase_source = lfe::PhaseSource::ArgumentOfLatitude;
  t.harmonics = 2;
  t.set_mask = lfe::setBit(lfe::SetId::AB) | lfe::setBit(lfe::SetId::AC) | lfe::setBit(lfe::SetId::Ext);
  t.ext_cover_start_rad = 0.0;
  t.ext_cover_length_rad = lfe::math::kTwoPi;  // the whole orbit observed
  lfe::DatumSet& ab = t.sets[static_cast<int>(lfe::SetId::AB)];
  setAxis(ab.axis[0], 1.5, 4.0, -2.0, 0.5, 0.25);
  setAxis(ab.axis[1], -3.0, 2.5, 1.0, -0.75, 0.0);
  setAxis(ab.axis[2], 0.5, -1.5, 3.0, 0.0, 0.5);
  lfe::DatumSet& ac = t.sets[static_cast<int>(lfe::SetId::AC)];
  setAxis(ac.axis[0], -1.0, 3.0, 2.0, 0.25, -0.5);
  setAxis(ac.axis[1], 2.0, -2.0, 1.5, 0.0, 0.75);
  setAxis(ac.axis[2], 1.0, 1.0, -1.0, 0.5, 0.0);
  lfe::DatumSet& ext = t.sets[static_cast<int>(lfe::SetId::Ext)];
  setAxis(ext.axis[0], 7.5, 3.0, -2.0, 1.0, 0.5);   // yaw
  setAxis(ext.axis[1], -5.0, 4.0, 1.5, 0.0, -1.0);  // roll
  setAxis(ext.axis[2], 25.0, -6.0, 2.5, 1.5, 0.0);  // pitch
  return t;
}

void externalCorrection(const lfe::CoefficientTable& table, double u_rad, double out_rad[3]) {
  const lfe::DatumSet& ext = table.sets[static_cast<int>(lfe::SetId::Ext)];
  for (int axis = 0; axis < lfe::kAxisCount; ++axis) out_rad[axis] = evaluate(ext.axis[axis], table.harmonics, u_rad);
}

void externalBound(const lfe::CoefficientTable& table, double out_rad[3]) {
  const lfe::DatumSet& ext = table.sets[static_cast<int>(lfe::SetId::Ext)];
  for (int axis = 0; axis < lfe::kAxisCount; ++axis) {
    const lfe::AxisCoefficients& c = ext.axis[axis];
    double sum = std::fabs(static_cast<double>(c.a0_arcsec));
    for (int n = 0; n < table.harmonics; ++n) {
      sum += std::fabs(static_cast<double>(c.a_arcsec[n])) + std::fabs(static_cast<double>(c.b_arcsec[n]));
    }
    out_rad[axis] = (table.harmonics + 2) * 0x1p-24 * sum * kArcsec_rad + 1e-12;
  }
}

int uplinkTable(const uint8_t* image, size_t length, double release_t_s, UplinkLink& uplink) {
  lfe::TableCommand cmd{};
  cmd.t_s = release_t_s;
  cmd.table_id = kTableId;
  cmd.code = lfe::TcCode::Load;
  cmd.image_length = static_cast<uint16_t>(length);
  const size_t half = length / 2;
  const size_t segment[2][2] = {{0, half}, {half, length - half}};  // offset, octets
  int queued = 0;
  for (const auto& seg : segment) {
    if (seg[1] > lfe::hal::kMaxLoadSegmentBytes) return 0;
    cmd.seq_count = static_cast<uint16_t>(queued);
    cmd.offset = static_cast<uint16_t>(seg[0]);
    cmd.length = static_cast<uint16_t>(seg[1]);
    cmd.data = image + seg[0];
    if (!queue(cmd, uplink)) return 0;
    ++queued;
  }
  cmd.code = lfe::TcCode::Validate;
  cmd.seq_count = static_cast<uint16_t>(queued);
  if (!queue(cmd, uplink)) return 0;
  ++queued;
  cmd.code = lfe::TcCode::Activate;
  cmd.seq_count = static_cast<uint16_t>(queued);
  cmd.activation = lfe::ActivationMode::NextCycle;
  if (!queue(cmd, uplink)) return 0;
  return queued + 1;
}

void receiveDownlink(DownlinkLink& link, Downlink& out) {
  uint8_t p[lfe::hal::kMaxDumpTmBytes];
  size_t n = 0;
  bool too_long = false;
  while (link.pop(p, sizeof p, n, too_long) || too_long) {
    const uint16_t apid = too_long || n < lfe::hal::kPrimaryHeaderBytes ? 0 : lfe::hal::getU16(p) & lfe::hal::kApidMask;
    bool ok = apid != 0;
    if (apid == lfe::hal::kApidAttitudeTm) {
      ok = out.attitude < Downlink::kMaxCycles && lfe::hal::decodeAttitudeTm(p, n, out.att[out.attitude]) == lfe::Reject::None;
      out.attitude += ok ? 1 : 0;
    } else if (apid == lfe::hal::kApidDiagnosticsTm) {
      ok = out.diagnostics < Downlink::kMaxCycles &&
           lfe::hal::decodeDiagnosticsTm(p, n, out.diag[out.diagnostics]) == lfe::Reject::None;
      out.diagnostics += ok ? 1 : 0;
    } else if (apid == lfe::hal::kApidTableAck) {
      lfe::hal::AckTm ack{};
      ok = lfe::hal::decodeAckTm(p, n, ack) == lfe::Reject::None;
      out.acks += ok ? 1 : 0;
      out.acks_refused += ok && ack.reason != static_cast<uint8_t>(lfe::AckReason::Accepted) ? 1 : 0;
    } else if (apid == lfe::hal::kApidTableEvent) {
      lfe::hal::EventTm ev{};
      ok = lfe::hal::decodeEventTm(p, n, ev) == lfe::Reject::None;
      out.events += ok ? 1 : 0;
      const bool ours = ok && ev.event.table_id == kTableId;
      out.activated = out.activated || (ours && ev.event.id == lfe::TableEventId::Activated);
      out.restored = out.restored || (ours && ev.event.id == lfe::TableEventId::StoreRestored);
      out.store_failed = out.store_failed || (ok && ev.event.id == lfe::TableEventId::StoreWriteFailed);
    } else if (ok) {
      ++out.other;  // status reports, dumps: not asked for here
    }
    out.bad += ok ? 0 : 1;
  }
}

}  // namespace integrator

// Encoders and decoders of the mission packets. Byte tables: docs/icd/*.md.
#include "codec/packets.hpp"

#include <cmath>

#include "codec/crc16.hpp"
#include "codec/frame.hpp"
#include "codec/space_packet.hpp"

#include "common/portability.hpp"

namespace lfe::hal {
namespace {

// ---------- shared pieces ----------

// IEEE-754 binary64: exponent all ones = infinity or NaN. Bit test, independent of -ffast-math.
bool isFiniteF64At(const uint8_t* p) { return ((getU64(p) >> 52) & 0x7FFu) != 0x7FFu; }

bool allFiniteF64(const uint8_t* p, int count) {
  for (int i = 0; i < count; ++i) {
    if (!isFiniteF64At(p + 8 * static_cast<size_t>(i))) return false;
  }
  return true;
}

double norm3(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }

void putQuat(uint8_t* p, const WireQuat& q) {
  putF64(p + 0, q.w);
  putF64(p + 8, q.x);
  putF64(p + 16, q.y);
  putF64(p + 24, q.z);
}

WireQuat getQuat(const uint8_t* p) {
  return WireQuat{getF64(p + 0), getF64(p + 8), getF64(p + 16), getF64(p + 24)};
}

void putF64Array3(uint8_t* p, const double (&v)[3]) {
  for (size_t i = 0; i < 3u; ++i) putF64(p + 8u * i, v[i]);
}

void getF64Array3(const uint8_t* p, double (&v)[3]) {
  for (size_t i = 0; i < 3u; ++i) v[i] = getF64(p + 8u * i);
}

}  // namespace

// ---------- star-sensor sample (docs/icd/star-sensor-packet.md) ----------

size_t encodeStarSample(const StarSample& in, uint8_t* buf, size_t cap) {
  namespace o = star_offset;
  if (static_cast<uint8_t>(in.head) >= static_cast<uint8_t>(kHeadCount)) return 0;
  if (!beginPacket(buf, cap, kStarSampleBytes, apidOfHead(in.head), in.seq_count, in.t_s)) {
    return 0;
  }
  putQuat(buf + o::kQw, in.q_j2000_from_sensor);
  putU16(buf + o::kStatus, in.status);
  putU8(buf + o::kStarsTracked, in.stars_tracked);
  putU8(buf + o::kSpare, 0u);
  return finishPacket(buf, kStarSampleBytes);
}

Reject decodeStarSample(const uint8_t* buf, size_t len, StarSample& out) {
  namespace o = star_offset;
  uint16_t apid = 0;
  const Reject frame = checkFrame(buf, len, kApidStarA, kApidStarC, kStarSampleBytes, apid);
  if (frame != Reject::None) return frame;
  const uint16_t status = getU16(buf + o::kStatus);
  if ((status & static_cast<uint16_t>(~star_status::kDefinedMask)) != 0u ||
      getU8(buf + o::kSpare) != 0u) {
    return Reject::ReservedBits;  // 7
  }
  if (!allFiniteF64(buf + o::kQw, 4)) return Reject::NotFinite;  // 8
  const WireQuat q = getQuat(buf + o::kQw);
  const double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!(std::fabs(norm - 1.0) <= kQuatNormTolerance)) return Reject::NonUnitQuaternion;  // 9
  StarSample s{};
  s.head = static_cast<Head>(apid - kApidStarA);
  s.seq_count = getU16(buf + 2) & kSeqCountMask;
  s.t_s = getCuc(buf + kCucOffset);
  s.q_j2000_from_sensor = q;
  s.status = status;
  s.stars_tracked = getU8(buf + o::kStarsTracked);
  out = s;
  return Reject::None;
}

// ---------- GPS navigation (docs/icd/gps-packet.md) ----------

size_t encodeGpsFix(const GpsFix& in, uint8_t* buf, size_t cap) {
  namespace o = gps_offset;
  if (!beginPacket(buf, cap, kGpsFixBytes, kApidGps, in.seq_count, in.t_s)) return 0;
  putF64Array3(buf + o::kRx, in.r_ecef_m);
  putF64Array3(buf + o::kVx, in.v_ecef_m_s);
  putU8(buf + o::kStatus, in.status);
  putU8(buf + o::kSatsUsed, in.sats_used);
  putU16(buf + o::kSpare, 0u);
  return finishPacket(buf, kGpsFixBytes);
}

Reject decodeGpsFix(const uint8_t* buf, size_t len, GpsFix& out) {
  namespace o = gps_offset;
  uint16_t apid = 0;
  const Reject frame = checkFrame(buf, len, kApidGps, kApidGps, kGpsFixBytes, apid);
  if (frame != Reject::None) return frame;
  const uint8_t status = getU8(buf + o::kStatus);
  if ((status & static_cast<uint8_t>(~gps_status::kDefinedMask)) != 0u ||
      getU16(buf + o::kSpare) != 0u) {
    return Reject::ReservedBits;  // 7
  }
  if (!allFiniteF64(buf + o::kRx, 6)) return Reject::NotFinite;  // 8
  GpsFix f{};
  getF64Array3(buf + o::kRx, f.r_ecef_m);
  getF64Array3(buf + o::kVx, f.v_ecef_m_s);
  const double radius_m = norm3(f.r_ecef_m[0], f.r_ecef_m[1], f.r_ecef_m[2]);
  const double speed_m_s = norm3(f.v_ecef_m_s[0], f.v_ecef_m_s[1], f.v_ecef_m_s[2]);
  if (!(radius_m >= kGpsRadiusMin_m && radius_m <= kGpsRadiusMax_m) ||
      !(speed_m_s <= kGpsSpeedMax_m_s)) {
    return Reject::OutOfRange;  // 9
  }
  f.seq_count = getU16(buf + 2) & kSeqCountMask;
  f.t_s = getCuc(buf + kCucOffset);
  f.status = status;
  f.sats_used = getU8(buf + o::kSatsUsed);
  out = f;
  return Reject::None;
}

// ---------- corrected-attitude TM (docs/icd/tm-packets.md) ----------

size_t encodeAttitudeTm(const AttitudeTm& in, uint8_t* buf, size_t cap) {
  namespace o = attitude_tm_offset;
  if (!beginPacket(buf, cap, kAttitudeTmBytes, kApidAttitudeTm, in.seq_count, in.t_s)) return 0;
  putQuat(buf + o::kQw, in.q_j2000_from_cam);
  putU8(buf + o::kMode, in.mode);
  putU8(buf + o::kSpare, 0u);
  putU16(buf + o::kFlags, in.flags);
  putU16(buf + o::kTableId, in.table_id);
  putF64(buf + o::kPhase, in.phase_rad);
  return finishPacket(buf, kAttitudeTmBytes);
}

Reject decodeAttitudeTm(const uint8_t* buf, size_t len, AttitudeTm& out) {
  namespace o = attitude_tm_offset;
  uint16_t apid = 0;
  const Reject frame =
      checkFrame(buf, len, kApidAttitudeTm, kApidAttitudeTm, kAttitudeTmBytes, apid);
  if (frame != Reject::None) return frame;
  const uint8_t mode = getU8(buf + o::kMode);
  const uint16_t flags = getU16(buf + o::kFlags);
  if ((mode & static_cast<uint8_t>(~kModeMask)) != 0u || getU8(buf + o::kSpare) != 0u ||
      (flags & static_cast<uint16_t>(~kOutFlagsDefinedMask)) != 0u) {
    return Reject::ReservedBits;  // 7
  }
  if (!allFiniteF64(buf + o::kQw, 4) || !isFiniteF64At(buf + o::kPhase)) {
    return Reject::NotFinite;  // 8
  }
  AttitudeTm tm{};
  tm.seq_count = getU16(buf + 2) & kSeqCountMask;
  tm.t_s = getCuc(buf + kCucOffset);
  tm.q_j2000_from_cam = getQuat(buf + o::kQw);
  tm.mode = mode;
  tm.flags = flags;
  tm.table_id = getU16(buf + o::kTableId);
  tm.phase_rad = getF64(buf + o::kPhase);
  out = tm;
  return Reject::None;
}

// ---------- diagnostics TM (docs/icd/tm-packets.md) ----------

size_t encodeDiagnosticsTm(const DiagnosticsTm& in, uint8_t* buf, size_t cap) {
  namespace o = diagnostics_tm_offset;
  if (!beginPacket(buf, cap, kDiagnosticsTmBytes, kApidDiagnosticsTm, in.seq_count, in.t_s)) {
    return 0;
  }
  putU8(buf + o::kMode, in.mode);
  putU8(buf + o::kIbaValidMask, in.iba_valid_mask);
  putF64Array3(buf + o::kIbaDeviation, in.iba_deviation_rad);
  putF64Array3(buf + o::kInternalCorrection, in.internal_correction_rad);
  putF64Array3(buf + o::kExternalCorrection, in.external_correction_rad);
  for (size_t i = 0; i < static_cast<size_t>(kDiagAcceptedSlots); ++i) {
    putU32(buf + o::kAccepted + 4u * i, in.accepted[i]);
  }
  for (size_t i = 0; i < static_cast<size_t>(kDiagRejectSlots); ++i) {
    putU32(buf + o::kRejected + 4u * i, in.rejected[i]);
  }
  return finishPacket(buf, kDiagnosticsTmBytes);
}

Reject decodeDiagnosticsTm(const uint8_t* buf, size_t len, DiagnosticsTm& out) {
  namespace o = diagnostics_tm_offset;
  uint16_t apid = 0;
  const Reject frame =
      checkFrame(buf, len, kApidDiagnosticsTm, kApidDiagnosticsTm, kDiagnosticsTmBytes, apid);
  if (frame != Reject::None) return frame;
  const uint8_t mode = getU8(buf + o::kMode);
  const uint8_t iba_mask = getU8(buf + o::kIbaValidMask);
  bool reserved_clear = (mode & static_cast<uint8_t>(~kModeMask)) == 0u &&
                        (iba_mask & static_cast<uint8_t>(~kIbaValidMaskDefined)) == 0u &&
                        getU32(buf + o::kRejected) == 0u;  // [0] = Reject::None: never counted
  // Counters of Reject codes not yet defined are reserved (0) in this issue of the ICD.
  for (size_t i = static_cast<size_t>(kRejectCount); i < static_cast<size_t>(kDiagRejectSlots);
       ++i) {
    if (getU32(buf + o::kRejected + 4u * i) != 0u) reserved_clear = false;
  }
  if (!reserved_clear) return Reject::ReservedBits;  // 7
  if (!allFiniteF64(buf + o::kIbaDeviation, 9)) return Reject::NotFinite;  // 8
  DiagnosticsTm tm{};
  tm.seq_count = getU16(buf + 2) & kSeqCountMask;
  tm.t_s = getCuc(buf + kCucOffset);
  tm.mode = mode;
  tm.iba_valid_mask = iba_mask;
  getF64Array3(buf + o::kIbaDeviation, tm.iba_deviation_rad);
  getF64Array3(buf + o::kInternalCorrection, tm.internal_correction_rad);
  getF64Array3(buf + o::kExternalCorrection, tm.external_correction_rad);
  for (size_t i = 0; i < static_cast<size_t>(kDiagAcceptedSlots); ++i) {
    tm.accepted[i] = getU32(buf + o::kAccepted + 4u * i);
  }
  for (size_t i = 0; i < static_cast<size_t>(kDiagRejectSlots); ++i) {
    tm.rejected[i] = getU32(buf + o::kRejected + 4u * i);
  }
  out = tm;
  return Reject::None;
}

// ---------- names ----------

size_t missionPacketBytes(uint16_t apid) {
  switch (apid) {
    case kApidStarA:
    case kApidStarB:
    case kApidStarC: return kStarSampleBytes;
    case kApidGps: return kGpsFixBytes;
    case kApidAttitudeTm: return kAttitudeTmBytes;
    case kApidDiagnosticsTm: return kDiagnosticsTmBytes;
    default: return 0;
  }
}

const char* rejectName(Reject reason) {
  // No default: -Wswitch (in -Wall, with -Werror) fails the build when a code is appended to
  // lfe::Reject without a name here.
  switch (reason) {
    case Reject::None: return "none";
    case Reject::Truncated: return "truncated";
    case Reject::BadHeader: return "bad_header";
    case Reject::WrongApid: return "wrong_apid";
    case Reject::LengthMismatch: return "length_mismatch";
    case Reject::BadCrc: return "bad_crc";
    case Reject::NotFinite: return "not_finite";
    case Reject::NonUnitQuaternion: return "non_unit_quaternion";
    case Reject::ReservedBits: return "reserved_bits";
    case Reject::SensorInvalid: return "sensor_invalid";
    case Reject::OutOfOrder: return "out_of_order";
    case Reject::Stale: return "stale";
    case Reject::OutOfRange: return "out_of_range";
    case Reject::kCount: return "unknown";
  }
  return "unknown";
}

}  // namespace lfe::hal

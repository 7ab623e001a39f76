// The mission's packets (docs/icd/): star-sensor sample, GPS navigation, corrected-attitude TM,
// diagnostics TM. The one codec for them: board (decode inputs, encode TM), simulator (encode
// inputs) and ground tools (decode TM) all call these functions.
//
// Every packet: CCSDS primary header (6) | CUC time (7) | fixed payload | CRC-16 (2); big-endian;
// f64 = IEEE-754 binary64 bit pattern (codec/space_packet.hpp). All four have a fixed size.
//
// Decoders take a buffer holding exactly one packet and check, in this order (first failure
// wins; docs/icd/README.md "Decoder check order"):
//   1 len < 6                                                        -> Truncated
//   2 version != 0, type != TM, secondary header flag != 1,
//     sequence flags != 11                                            -> BadHeader
//   3 APID not the decoder's                                          -> WrongApid
//   4 length field + 7 != the packet type's fixed size                -> LengthMismatch
//   5 len < fixed size -> Truncated;  len > fixed size                -> LengthMismatch
//   6 CRC over all octets before the last two != the last two         -> BadCrc
//   7 reserved bits or spare octets non-zero                          -> ReservedBits
//   8 any f64 field NaN or infinite                                   -> NotFinite
//   9 star: | |q| - 1 | > 1e-6                                        -> NonUnitQuaternion
//     GPS:  |r| outside [6.2e6, 8.4e6] m or |v| > 1.0e4 m/s           -> OutOfRange
// The output struct is written only when the result is Reject::None. Sensor-invalid status bits
// are not a decode error: they are decoded as they are (the on-board checks count SensorInvalid).
//
// Encoders write the packet and return its size, or 0 (nothing meaningful written) if cap is
// smaller than the packet, the time is not encodable as CUC (NaN, < 0, >= 2^32 s) or a head is
// not A/B/C. They do not validate field contents: what the struct holds goes on the wire (the
// decoders are where the checks are). Spare octets are always written 0; the sequence count is
// taken modulo 16384.
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/config.hpp"
#include "common/types.hpp"

namespace lfe::hal {

// ---- APIDs (docs/icd/README.md; values in fsw/common/config.hpp) ----
constexpr uint16_t kApidStarA = config::kApidStarA;
constexpr uint16_t kApidStarB = config::kApidStarB;
constexpr uint16_t kApidStarC = config::kApidStarC;
constexpr uint16_t kApidGps = config::kApidGps;
constexpr uint16_t kApidAttitudeTm = config::kApidAttitudeTm;
constexpr uint16_t kApidDiagnosticsTm = config::kApidDiagnosticsTm;

constexpr uint16_t apidOfHead(Head head) {
  return head == Head::A ? kApidStarA : (head == Head::B ? kApidStarB : kApidStarC);
}

// ---- packet sizes [octets], primary header to CRC inclusive ----
constexpr size_t kStarSampleBytes = 51;      // length field 44
constexpr size_t kGpsFixBytes = 67;          // length field 60
constexpr size_t kAttitudeTmBytes = 61;      // length field 54
constexpr size_t kDiagnosticsTmBytes = 169;  // length field 162
constexpr size_t kMaxMissionPacketBytes = kDiagnosticsTmBytes;

// ---- field offsets (docs/icd/*.md byte tables) ----
namespace star_offset {
constexpr size_t kQw = 13, kQx = 21, kQy = 29, kQz = 37, kStatus = 45, kStarsTracked = 47,
                 kSpare = 48, kCrc = 49;
}
namespace gps_offset {
constexpr size_t kRx = 13, kRy = 21, kRz = 29, kVx = 37, kVy = 45, kVz = 53, kStatus = 61,
                 kSatsUsed = 62, kSpare = 63, kCrc = 65;
}
namespace attitude_tm_offset {
constexpr size_t kQw = 13, kQx = 21, kQy = 29, kQz = 37, kMode = 45, kSpare = 46, kFlags = 47,
                 kTableId = 49, kPhase = 51, kCrc = 59;
}
namespace diagnostics_tm_offset {
constexpr size_t kMode = 13, kIbaValidMask = 14, kIbaDeviation = 15, kInternalCorrection = 39,
                 kExternalCorrection = 63, kAccepted = 87, kRejected = 103, kCrc = 167;
}

// ---- checks ----
constexpr double kQuatNormTolerance = config::kQuatNormTolerance;  // | |q| - 1 | limit [-]
constexpr double kGpsRadiusMin_m = config::kGpsRadiusMin_m;        // [m] |r| lower limit
constexpr double kGpsRadiusMax_m = config::kGpsRadiusMax_m;        // [m] |r| upper limit
constexpr double kGpsSpeedMax_m_s = config::kGpsSpeedMax_m_s;      // [m/s] |v| upper limit
constexpr uint8_t kModeMask = 0x07u;            // lfe::Mode uses bits 0-2; bits 3-7 reserved
constexpr uint8_t kIbaValidMaskDefined = 0x07u; // bit p = Pair p measured; bits 3-7 reserved
// out_flags bits defined in common/types.hpp; the others are reserved.
constexpr uint16_t kOutFlagsDefinedMask = out_flags::kDefinedMask;

// ---- TM structs ----
// Corrected attitude, one per on-board cycle (APID 0x120).
struct AttitudeTm {
  uint16_t seq_count;          // CCSDS sequence count (14 bits on the wire)
  double t_s;                  // [s GPS] cycle epoch
  WireQuat q_j2000_from_cam;   // [-] camera frame to J2000; identity when mode = None
  uint8_t mode;                // lfe::Mode
  uint16_t flags;              // lfe::out_flags
  uint16_t table_id;           // active coefficient table, 0 = none
  double phase_rad;            // [rad] LFE model phase of this cycle, [0, 2 pi); 0 if unavailable
};

constexpr int kDiagRejectSlots = 16;  // rejected[] entries on the wire (Reject codes, append only)
static_assert(kRejectCount <= kDiagRejectSlots, "diagnostics TM has 16 reject counters");
constexpr int kDiagAcceptedSlots = 4;  // A, B, C, GPS

// Diagnostics, one per on-board cycle (APID 0x121).
struct DiagnosticsTm {
  uint16_t seq_count;
  double t_s;                          // [s GPS] cycle epoch
  uint8_t mode;                        // lfe::Mode
  uint8_t iba_valid_mask;              // bit p: pair p (AB=0, AC=1, BC=2) measured this cycle
  double iba_deviation_rad[3];         // [rad] inter-boresight angle minus nominal, per pair
  double internal_correction_rad[3];   // [rad] applied internal datum correction yaw, roll, pitch
  double external_correction_rad[3];   // [rad] applied external datum correction yaw, roll, pitch
  uint32_t accepted[kDiagAcceptedSlots];  // [-] packets accepted since start: A, B, C, GPS
  uint32_t rejected[kDiagRejectSlots];    // [-] packets rejected, index = lfe::Reject code,
                                          // summed over sources; [0] (None) is 0
};

// ---- codec ----
size_t encodeStarSample(const StarSample& in, uint8_t* buf, size_t cap);
Reject decodeStarSample(const uint8_t* buf, size_t len, StarSample& out);  // APIDs 0x101-0x103

size_t encodeGpsFix(const GpsFix& in, uint8_t* buf, size_t cap);
Reject decodeGpsFix(const uint8_t* buf, size_t len, GpsFix& out);

size_t encodeAttitudeTm(const AttitudeTm& in, uint8_t* buf, size_t cap);
Reject decodeAttitudeTm(const uint8_t* buf, size_t len, AttitudeTm& out);

size_t encodeDiagnosticsTm(const DiagnosticsTm& in, uint8_t* buf, size_t cap);
Reject decodeDiagnosticsTm(const uint8_t* buf, size_t len, DiagnosticsTm& out);

// The fixed total size of the mission packet type an APID names, 0 for an APID that is not ours
// (host framing uses it to check a length field before trusting it).
size_t missionPacketBytes(uint16_t apid);

// Stable snake_case name of a reason ("none", "truncated", "bad_crc", ...), for summaries and
// CSV headers. "unknown" for values outside the enum.
const char* rejectName(Reject reason);

}  // namespace lfe::hal

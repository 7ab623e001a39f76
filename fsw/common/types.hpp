// Shared on-board data types: decoded inputs, reason codes, mode and flag encodings.
// Units and frames are in every name or comment. Time is GPS time in seconds since the GPS epoch
// (1980-01-06T00:00:00), as a double (resolution about 0.2 us in this era).
#pragma once

#include <cstddef>
#include <cstdint>

namespace lfe {

constexpr int kHeadCount = 3;   // star-tracker heads A, B, C
constexpr int kPairCount = 3;   // AB, AC, BC

enum class Head : uint8_t { A = 0, B = 1, C = 2 };
enum class Pair : uint8_t { AB = 0, AC = 1, BC = 2 };

// Mode = the set of heads that contribute this cycle, as a bit mask: bit0 A, bit1 B, bit2 C.
// The wire, the table and the CSV use the same numbers.
enum class Mode : uint8_t { None = 0, A = 1, B = 2, AB = 3, C = 4, AC = 5, BC = 6, ABC = 7 };

// Hamilton quaternion, scalar first, as on the wire. q_j2000_from_x maps x-frame vectors into J2000.
struct WireQuat {
  double w;
  double x;
  double y;
  double z;
};

// Star-sensor status word (ICD star-sensor packet, offset 45).
namespace star_status {
constexpr uint16_t kAttitudeValid = 1u << 0;  // the head reports a valid attitude solution
constexpr uint16_t kSunInFov = 1u << 1;       // blinded by the sun exclusion angle
constexpr uint16_t kEarthInFov = 1u << 2;     // blinded by the Earth limb
constexpr uint16_t kMoonInFov = 1u << 3;      // moon in the field of view (solution may be valid)
constexpr uint16_t kTracking = 1u << 4;       // tracking mode (0: lost-in-space acquisition)
constexpr uint16_t kDefinedMask = 0x001Fu;    // other bits are reserved and must be 0
}  // namespace star_status

// GPS receiver status byte (ICD GPS packet, offset 61).
namespace gps_status {
constexpr uint8_t kFixValid = 1u << 0;  // 3-D navigation fix
constexpr uint8_t kDefinedMask = 0x01u;
}  // namespace gps_status

// One decoded star-sensor sample.
struct StarSample {
  Head head;
  uint16_t seq_count;             // CCSDS packet sequence count
  double t_s;                     // [s GPS] measurement time of the attitude
  WireQuat q_j2000_from_sensor;   // [-] sensor frame (boresight +Z) to J2000
  uint16_t status;                // star_status bits
  uint8_t stars_tracked;          // [-]
};

// One decoded GPS navigation solution.
struct GpsFix {
  uint16_t seq_count;
  double t_s;                 // [s GPS] time of fix
  double r_ecef_m[3];         // [m] WGS84/ITRF position
  double v_ecef_m_s[3];       // [m/s] velocity relative to the rotating ECEF frame
  uint8_t status;             // gps_status bits
  uint8_t sats_used;          // [-]
};

// Why an input was not used. One list for the decoders (hal) and the on-board checks (fsw),
// so that every received packet is counted exactly once: accepted, or rejected for one reason.
// The numbers are on the wire (diagnostics TM counters): append only.
enum class Reject : uint8_t {
  None = 0,              // accepted
  Truncated = 1,         // fewer bytes than a header or than the header's length field says
  BadHeader = 2,         // CCSDS version/type/secondary-header flag/sequence flags wrong
  WrongApid = 3,         // APID is not the one this decoder reads
  LengthMismatch = 4,    // length field differs from this packet type's fixed length
  BadCrc = 5,            // CRC-16 packet error control does not match
  NotFinite = 6,         // NaN or infinity in a floating-point field
  NonUnitQuaternion = 7, // | |q| - 1 | above the tolerance
  ReservedBits = 8,      // reserved bits or spare bytes not zero
  SensorInvalid = 9,     // the head or receiver flags its own solution invalid
  OutOfOrder = 10,       // time tag not later than the head's latest accepted sample (duplicates too)
  Stale = 11,            // time tag too far behind the cycle epoch to be used
  OutOfRange = 12,       // a value outside its physical range (e.g. GPS radius, time in future)
  kCount = 13
};
constexpr int kRejectCount = static_cast<int>(Reject::kCount);

// Where an input came from, for the counters.
enum class Source : uint8_t { HeadA = 0, HeadB = 1, HeadC = 2, Gps = 3, Unknown = 4, kCount = 5 };
constexpr int kSourceCount = static_cast<int>(Source::kCount);

// Output flags of one cycle (attitude TM, CSV). Bits not listed are reserved (0).
namespace out_flags {
constexpr uint16_t kAttitudeValid = 1u << 0;       // mode != None: q_j2000_from_cam is meaningful
constexpr uint16_t kInternalCorrected = 1u << 1;   // this mode's datum set was applied
constexpr uint16_t kExternalCorrected = 1u << 2;   // the reference-to-camera set was applied
constexpr uint16_t kExtrapolated = 1u << 3;        // at least one head was extrapolated to the epoch
constexpr uint16_t kDegraded = 1u << 4;            // fewer than three heads
constexpr uint16_t kSingleHead = 1u << 5;          // one head only (roll about its boresight is weak)
constexpr uint16_t kNoTable = 1u << 6;             // no coefficient table installed
constexpr uint16_t kTableOutOfWindow = 1u << 7;    // table installed but outside its validity window
constexpr uint16_t kModeUncalibrated = 1u << 8;    // table has no datum set for this mode
constexpr uint16_t kPhaseUnavailable = 1u << 9;    // no usable phase (GPS absent or too old)
constexpr uint16_t kPhasePropagated = 1u << 10;    // phase propagated from a GPS fix older than 1.5 s
constexpr uint16_t kExternalOutOfCoverage = 1u << 11;  // phase outside the external set's coverage
constexpr uint16_t kIbaAlarm = 1u << 12;           // an inter-boresight deviation above the alarm limit
constexpr uint16_t kDefinedMask = 0x1FFFu;         // bits 13-15 are reserved (0)
}  // namespace out_flags

constexpr Source sourceOf(Head h) { return static_cast<Source>(static_cast<uint8_t>(h)); }

}  // namespace lfe

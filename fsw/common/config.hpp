// The mission configuration of the on-board component, in one place: every capacity, APID and
// default limit, each with the bound it must stay within (checked at compile time). As with cFE's
// default_*_cfg.h files, a mission changes values without editing this file. It writes a header
// of its own that #defines the LFE_CFG_* macros it changes, and names that header in
// LFE_MISSION_CONFIG on every compilation that includes fsw/ or hal/ headers, e.g.
//   -DLFE_MISSION_CONFIG='"my_mission_cfg.hpp"'
// (CMake: the cache variables LFE_MISSION_CONFIG and LFE_MISSION_CONFIG_DIR, which the lfe_fsw
// library carries to its users). The default of each value is the one the ICDs and the design
// notes state; docs/design/configuration.md lists them with their users.
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(LFE_MISSION_CONFIG)
#include LFE_MISSION_CONFIG
#endif

// ---- capacities ----
#ifndef LFE_CFG_HEAD_HISTORY
#define LFE_CFG_HEAD_HISTORY 8  // samples kept per head (0.8 s at 10 Hz)
#endif
#ifndef LFE_CFG_MAX_PACKETS_PER_PORT
#define LFE_CFG_MAX_PACKETS_PER_PORT 64  // packets drained from one input port per cycle
#endif
#ifndef LFE_CFG_MAX_TC_BYTES
#define LFE_CFG_MAX_TC_BYTES 1024  // largest telecommand packet the board holds [octets]
#endif
#ifndef LFE_CFG_MAX_TABLE_EVENTS
#define LFE_CFG_MAX_TABLE_EVENTS 8  // table events queued between two sends
#endif
#ifndef LFE_CFG_SLICE_OCTETS
#define LFE_CFG_SLICE_OCTETS 64  // CRC / compare / copy octets of table-service work per cycle
#endif
#ifndef LFE_CFG_MIN_DUMP_SEGMENT_BYTES
#define LFE_CFG_MIN_DUMP_SEGMENT_BYTES 64  // smallest dump segment a DUMP may ask for [octets]
#endif
#ifndef LFE_CFG_MAX_DUMP_SEGMENT_BYTES
#define LFE_CFG_MAX_DUMP_SEGMENT_BYTES 128  // dump segment cap, one segment per cycle [octets]
#endif

// ---- APIDs (docs/icd/README.md) ----
#ifndef LFE_CFG_APID_STAR_A
#define LFE_CFG_APID_STAR_A 0x101
#endif
#ifndef LFE_CFG_APID_STAR_B
#define LFE_CFG_APID_STAR_B 0x102
#endif
#ifndef LFE_CFG_APID_STAR_C
#define LFE_CFG_APID_STAR_C 0x103
#endif
#ifndef LFE_CFG_APID_GPS
#define LFE_CFG_APID_GPS 0x110
#endif
#ifndef LFE_CFG_APID_ATTITUDE_TM
#define LFE_CFG_APID_ATTITUDE_TM 0x120
#endif
#ifndef LFE_CFG_APID_DIAGNOSTICS_TM
#define LFE_CFG_APID_DIAGNOSTICS_TM 0x121
#endif
#ifndef LFE_CFG_APID_TABLE_TC
#define LFE_CFG_APID_TABLE_TC 0x130
#endif
#ifndef LFE_CFG_APID_TABLE_ACK
#define LFE_CFG_APID_TABLE_ACK 0x131
#endif
#ifndef LFE_CFG_APID_TABLE_EVENT
#define LFE_CFG_APID_TABLE_EVENT 0x132
#endif
#ifndef LFE_CFG_APID_TABLE_STATUS
#define LFE_CFG_APID_TABLE_STATUS 0x133
#endif
#ifndef LFE_CFG_APID_TABLE_DUMP
#define LFE_CFG_APID_TABLE_DUMP 0x134
#endif

// ---- input checks of the decoders (docs/icd/star-sensor-packet.md, gps-packet.md) ----
#ifndef LFE_CFG_QUAT_NORM_TOLERANCE
#define LFE_CFG_QUAT_NORM_TOLERANCE 1e-6  // | |q| - 1 | limit of a star sample [-]
#endif
#ifndef LFE_CFG_GPS_RADIUS_MIN_M
#define LFE_CFG_GPS_RADIUS_MIN_M 6.2e6  // |r| lower limit of a GPS fix [m]
#endif
#ifndef LFE_CFG_GPS_RADIUS_MAX_M
#define LFE_CFG_GPS_RADIUS_MAX_M 8.4e6  // |r| upper limit [m]
#endif
#ifndef LFE_CFG_GPS_SPEED_MAX_M_S
#define LFE_CFG_GPS_SPEED_MAX_M_S 1.0e4  // |v| upper limit [m/s]
#endif
#ifndef LFE_CFG_MAX_GPS_PHASE_STEP_RAD
#define LFE_CFG_MAX_GPS_PHASE_STEP_RAD 1e-3  // a new fix's u against the last one's propagated (CMP-013)
#endif

// ---- default limits of the cycle (CompensatorConfig; the mission file may set each) ----
#ifndef LFE_CFG_MAX_INTERPOLATION_GAP_S
#define LFE_CFG_MAX_INTERPOLATION_GAP_S 0.6  // a 10 Hz head may drop up to five samples in a row
#endif
#ifndef LFE_CFG_MAX_EXTRAPOLATION_S
#define LFE_CFG_MAX_EXTRAPOLATION_S 0.3
#endif
#ifndef LFE_CFG_MIN_EXTRAPOLATION_BASE_S
#define LFE_CFG_MIN_EXTRAPOLATION_BASE_S 0.05  // half a 10 Hz period: noise gain at most 7 at 0.3 s
#endif
#ifndef LFE_CFG_MAX_SAMPLE_AGE_S
#define LFE_CFG_MAX_SAMPLE_AGE_S 2.0
#endif
#ifndef LFE_CFG_MAX_FUTURE_S
#define LFE_CFG_MAX_FUTURE_S 2.0  // a wrong (future) time tag must not block the head
#endif
#ifndef LFE_CFG_GPS_MAX_AGE_S
#define LFE_CFG_GPS_MAX_AGE_S 60.0  // u propagated at the orbit rate: ~1e-6 rad drift per minute
#endif
#ifndef LFE_CFG_GPS_FRESH_S
#define LFE_CFG_GPS_FRESH_S 1.5  // a 1 Hz receiver that missed one fix
#endif
#ifndef LFE_CFG_IBA_ALARM_ARCSEC
#define LFE_CFG_IBA_ALARM_ARCSEC 120.0  // twice Wang et al.'s largest variation (+/-50")
#endif

namespace lfe::config {

constexpr unsigned kHeadHistory = LFE_CFG_HEAD_HISTORY;
constexpr int kMaxPacketsPerPort = LFE_CFG_MAX_PACKETS_PER_PORT;
constexpr size_t kMaxTcBytes = LFE_CFG_MAX_TC_BYTES;
constexpr int kMaxTableEvents = LFE_CFG_MAX_TABLE_EVENTS;
constexpr size_t kSliceOctets = LFE_CFG_SLICE_OCTETS;
constexpr uint16_t kMinDumpSegmentBytes = LFE_CFG_MIN_DUMP_SEGMENT_BYTES;
constexpr uint16_t kMaxDumpSegmentBytes = LFE_CFG_MAX_DUMP_SEGMENT_BYTES;

constexpr uint16_t kApidStarA = LFE_CFG_APID_STAR_A;
constexpr uint16_t kApidStarB = LFE_CFG_APID_STAR_B;
constexpr uint16_t kApidStarC = LFE_CFG_APID_STAR_C;
constexpr uint16_t kApidGps = LFE_CFG_APID_GPS;
constexpr uint16_t kApidAttitudeTm = LFE_CFG_APID_ATTITUDE_TM;
constexpr uint16_t kApidDiagnosticsTm = LFE_CFG_APID_DIAGNOSTICS_TM;
constexpr uint16_t kApidTableTc = LFE_CFG_APID_TABLE_TC;
constexpr uint16_t kApidTableAck = LFE_CFG_APID_TABLE_ACK;
constexpr uint16_t kApidTableEvent = LFE_CFG_APID_TABLE_EVENT;
constexpr uint16_t kApidTableStatus = LFE_CFG_APID_TABLE_STATUS;
constexpr uint16_t kApidTableDump = LFE_CFG_APID_TABLE_DUMP;

constexpr double kQuatNormTolerance = LFE_CFG_QUAT_NORM_TOLERANCE;
constexpr double kGpsRadiusMin_m = LFE_CFG_GPS_RADIUS_MIN_M;
constexpr double kGpsRadiusMax_m = LFE_CFG_GPS_RADIUS_MAX_M;
constexpr double kGpsSpeedMax_m_s = LFE_CFG_GPS_SPEED_MAX_M_S;
constexpr double kMaxGpsPhaseStep_rad = LFE_CFG_MAX_GPS_PHASE_STEP_RAD;

constexpr double kMaxInterpolationGap_s = LFE_CFG_MAX_INTERPOLATION_GAP_S;
constexpr double kMaxExtrapolation_s = LFE_CFG_MAX_EXTRAPOLATION_S;
constexpr double kMinExtrapolationBase_s = LFE_CFG_MIN_EXTRAPOLATION_BASE_S;
constexpr double kMaxSampleAge_s = LFE_CFG_MAX_SAMPLE_AGE_S;
constexpr double kMaxFuture_s = LFE_CFG_MAX_FUTURE_S;
constexpr double kGpsMaxAge_s = LFE_CFG_GPS_MAX_AGE_S;
constexpr double kGpsFresh_s = LFE_CFG_GPS_FRESH_S;
constexpr double kIbaAlarm_arcsec = LFE_CFG_IBA_ALARM_ARCSEC;

// ---- bounds ----
// Capacities: the cycle's loops and the static state are sized from them (8 KiB of state on the
// Cortex-M7 with the defaults, tests/targets/budgets.py).
static_assert(kHeadHistory >= 2 && kHeadHistory <= 32, "LFE_CFG_HEAD_HISTORY: 2..32 samples");
static_assert(kMaxPacketsPerPort >= 1 && kMaxPacketsPerPort <= 1024, "LFE_CFG_MAX_PACKETS_PER_PORT: 1..1024");
// A LOAD carries 25 octets of overhead; 64 leaves room for the shortest useful segment.
static_assert(kMaxTcBytes >= 64 && kMaxTcBytes <= 4096, "LFE_CFG_MAX_TC_BYTES: 64..4096 octets");
static_assert(kMaxTableEvents >= 1 && kMaxTableEvents <= 64, "LFE_CFG_MAX_TABLE_EVENTS: 1..64");
static_assert(kSliceOctets >= 16 && kSliceOctets <= 1024, "LFE_CFG_SLICE_OCTETS: 16..1024 octets");
static_assert(kMinDumpSegmentBytes >= 16 && kMinDumpSegmentBytes <= kMaxDumpSegmentBytes,
              "LFE_CFG_MIN_DUMP_SEGMENT_BYTES: 16..LFE_CFG_MAX_DUMP_SEGMENT_BYTES");
static_assert(kMaxDumpSegmentBytes <= 1024, "LFE_CFG_MAX_DUMP_SEGMENT_BYTES: at most 1024 octets");

// APIDs: 11 bits, 0x7FF is the idle packet's; all distinct, so that every packet has one reader.
constexpr uint16_t kApids[] = {kApidStarA, kApidStarB, kApidStarC, kApidGps, kApidAttitudeTm, kApidDiagnosticsTm,
                               kApidTableTc, kApidTableAck, kApidTableEvent, kApidTableStatus, kApidTableDump};
constexpr bool apidsValid() {
  const int n = static_cast<int>(sizeof kApids / sizeof kApids[0]);
  for (int i = 0; i < n; ++i) {
    if (kApids[i] >= 0x7FFu) return false;
    for (int j = i + 1; j < n; ++j) {
      if (kApids[i] == kApids[j]) return false;
    }
  }
  return true;
}
static_assert(apidsValid(), "LFE_CFG_APID_*: each below 0x7FF and all distinct");
// The star-sensor decoder takes the head from the APID's offset to head A's (one range check).
static_assert(kApidStarB == kApidStarA + 1u && kApidStarC == kApidStarA + 2u,
              "LFE_CFG_APID_STAR_A/B/C: three consecutive APIDs (A, A + 1, A + 2)");

static_assert(kQuatNormTolerance > 0.0 && kQuatNormTolerance <= 1e-3, "LFE_CFG_QUAT_NORM_TOLERANCE: (0, 1e-3]");
static_assert(kGpsRadiusMin_m > 0.0 && kGpsRadiusMin_m < kGpsRadiusMax_m && kGpsRadiusMax_m <= 1e9,
              "LFE_CFG_GPS_RADIUS_MIN_M < LFE_CFG_GPS_RADIUS_MAX_M, within (0, 1e9] m");
static_assert(kGpsSpeedMax_m_s > 0.0 && kGpsSpeedMax_m_s <= 1e5, "LFE_CFG_GPS_SPEED_MAX_M_S: (0, 1e5] m/s");
static_assert(kMaxGpsPhaseStep_rad > 0.0 && kMaxGpsPhaseStep_rad <= 0.1, "LFE_CFG_MAX_GPS_PHASE_STEP_RAD: (0, 0.1]");

// Default limits: positive, as Compensator::configure requires of every limit.
static_assert(kMaxInterpolationGap_s > 0.0 && kMaxExtrapolation_s >= 0.0 && kMinExtrapolationBase_s > 0.0 &&
                  kMaxSampleAge_s > 0.0 && kMaxFuture_s > 0.0 && kGpsMaxAge_s > 0.0 && kGpsFresh_s > 0.0 &&
                  kIbaAlarm_arcsec > 0.0,
              "LFE_CFG_ default limits: each > 0 (max extrapolation >= 0)");

}  // namespace lfe::config

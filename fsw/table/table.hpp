// Coefficient-table image format v2 (docs/icd/coefficient-table.md): the decoded form, and the
// one codec for it (encode: ground tools and table dump; decode + validate: board). v2: the body
// coefficients are IEEE-754 binary32 instead of v1's binary64, which halves the decoded table,
// the raw image buffer and the uplink volume (docs/design/table.md, "binary32 coefficients").
// Requirement IDs: docs/design/table.md (TBL-xxx).
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/types.hpp"

namespace lfe {

constexpr int kMaxHarmonics = 8;  // compile-time maximum M of the Fourier model
constexpr int kAxisCount = 3;     // yaw (about body z), roll (x), pitch (y): docs/icd order

// Datum sets in image order. Mode sets map that mode's datum onto the reference datum; the
// reference pair's own set is the identity and is never stored. Ext maps the reference datum
// onto the camera.
enum class SetId : uint8_t { AB = 0, AC = 1, BC = 2, A = 3, B = 4, C = 5, ABC = 6, Ext = 7, kCount = 8 };
constexpr int kSetCount = static_cast<int>(SetId::kCount);

enum class PhaseSource : uint8_t {
  Time = 0,              // u = omega0 (t - t0)          (seed eq. 1)
  ArgumentOfLatitude = 1 // u from the GPS ECEF state     (BRIEF: does not drift with the period)
};

// A table coefficient [arcsec]: binary32, the wire type (format v2), so that the decoded table
// holds exactly the numbers of the image and a dump re-encodes bit for bit.
typedef float Coefficient;

// The one rounding of a ground-computed coefficient to the table's binary32 (round to nearest
// even): every ground tool that fills a CoefficientTable goes through it, so the numbers the
// simulator, the fit and the board use are the same. Values beyond the binary32 range become
// +-infinity (refused by the validator: NotFinite).
inline Coefficient toCoefficient(double arcsec) { return static_cast<Coefficient>(arcsec); }

// One axis: a0 + sum_{n=1..M} (a[n-1] cos(n u) + b[n-1] sin(n u)) [arcsec]. Unused harmonics are 0.
struct AxisCoefficients {
  Coefficient a0_arcsec;
  Coefficient a_arcsec[kMaxHarmonics];
  Coefficient b_arcsec[kMaxHarmonics];
};

struct DatumSet {
  AxisCoefficients axis[kAxisCount];  // [0] yaw, [1] roll, [2] pitch
};

struct CoefficientTable {
  uint16_t table_id;
  uint32_t created_gps_s;       // [s GPS]
  uint32_t valid_from_gps_s;    // [s GPS] first second the table may be applied
  uint32_t valid_until_gps_s;   // [s GPS] the table is not applied at or after this time
  Pair reference;               // reference datum
  PhaseSource phase_source;
  uint8_t harmonics;            // M, 0..kMaxHarmonics
  uint8_t set_mask;             // bit i set: set SetId(i) is present (calibrated)
  double t0_gps_s;              // [s GPS] time-phase epoch (Time source), else 0
  double omega0_rad_s;          // [rad/s] time-phase rate (Time source), else 0
  double ext_cover_start_rad;   // [rad] phase interval where the external set was observed:
  double ext_cover_length_rad;  // [rad] [start, start+length); length 2 pi = full orbit
  DatumSet sets[kSetCount];     // only sets in set_mask are meaningful (others are zero)
};

enum class TableStatus : uint8_t {
  Ok = 0,
  TooShort = 1,           // shorter than header + CRC
  BadMagic = 2,
  BadVersion = 3,
  LengthMismatch = 4,     // length field differs from the bytes received or from what M/mask imply
  BadCrc = 5,
  BadReference = 6,
  BadPhaseSource = 7,
  BadHarmonicCount = 8,   // M > kMaxHarmonics
  BadPhaseParameters = 9, // Time: omega0 outside range / t0 not finite; ArgLat: t0, omega0 not 0
  BadWindow = 10,         // valid_until <= valid_from
  BadCoverage = 11,       // cover start outside [0, 2 pi) or length outside (0, 2 pi]
  NotFinite = 12,         // a NaN or infinity anywhere
  CoefficientRange = 13,  // sum of |coefficients| of an axis above kMaxAxisSumArcsec
  BadSetMask = 14,        // the reference pair's set present
  ReservedNonZero = 15,   // reserved bytes not 0
  kCount = 16
};

constexpr double kMaxAxisSumArcsec = 3600.0;  // bounds every correction angle to 1 degree

// Image layout constants (docs/icd/coefficient-table.md).
constexpr uint32_t kTableMagic = 0x4C464554u;  // "LFET" as the 4 big-endian bytes 4C 46 45 54
constexpr uint16_t kTableFormatVersion = 2;  // v1 (f64 body) is refused: BadVersion
constexpr size_t kTableHeaderSize = 64;        // fixed header, reserved bytes included
constexpr size_t kTableCrcSize = 4;            // CRC-32 trailer (table/crc32.hpp)
constexpr size_t kCoefficientSize = 4;         // f32 per body value
constexpr double kMaxOmega0RadS = 0.01;        // Time phase: omega0 in (0, kMaxOmega0RadS]

// Bit of a set in CoefficientTable::set_mask.
constexpr uint8_t setBit(SetId s) { return static_cast<uint8_t>(1u << static_cast<unsigned>(s)); }
// The mode set of a pair (the reference pair's set is the identity and never present).
constexpr SetId setOf(Pair p) { return static_cast<SetId>(static_cast<uint8_t>(p)); }
// Number of present sets in a mask (popcount).
constexpr int setCount(uint8_t mask) {
  int n = 0;
  for (int i = 0; i < kSetCount; ++i) {
    n += static_cast<int>((static_cast<unsigned>(mask) >> static_cast<unsigned>(i)) & 1u);
  }
  return n;
}

// Bytes of an image with M harmonics and n_sets present sets:
// kTableHeaderSize + n_sets * 3 * (1 + 2 M) * 4 + kTableCrcSize; 0 if M is outside
// 0..kMaxHarmonics or n_sets outside 0..kSetCount.
size_t tableImageSize(int harmonics, int n_sets);
constexpr size_t kMaxTableImageSize = 64 + 8 * 3 * (1 + 2 * 8) * 4 + 4;  // 1,700: upper bound for buffers

// Decode and validate an image. On Ok, out holds the table; otherwise out is unchanged.
TableStatus decodeTable(const uint8_t* image, size_t length, CoefficientTable& out);

// The same checks in the same order without a decoded copy (no CoefficientTable on the stack:
// the uplink's VALIDATE runs in the cycle's thread). On Ok, *table_id (if not null) receives the
// image's table_id. decodeTable is this followed by the copy into out.
TableStatus validateTable(const uint8_t* image, size_t length, uint16_t* table_id);

// Encode a table into buf (capacity cap). Returns the bytes written, 0 if cap is too small or the
// table's own fields are out of range (harmonics > max). The CRC is computed here.
size_t encodeTable(const CoefficientTable& table, uint8_t* buf, size_t cap);

// Stable snake_case name of a status ("ok", "bad_crc", ...); "unknown" for values >= kCount.
const char* tableStatusName(TableStatus s);

}  // namespace lfe

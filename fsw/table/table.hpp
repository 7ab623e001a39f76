// Coefficient-table image format v2 (docs/icd/coefficient-table.md): the decoded form, and the
// one codec for it (encode: ground tools and table dump; decode + validate: board). v2: the body
// coefficients are IEEE-754 binary32 instead of v1's binary64, which halves the decoded table,
// the raw image buffer and the uplink volume (docs/design/table.md, "binary32 coefficients").
// Requirement IDs: docs/design/table.md (TBL-xxx).
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/config.hpp"
#include "common/types.hpp"
#include "table/crc32.hpp"

namespace lfe {

constexpr int kMaxHarmonics = 8;  // compile-time maximum M of the Fourier model
constexpr int kAxisCount = 3;     // yaw (about body z), roll (x), pitch (y): docs/icd order

// Datum sets in image order. Mode sets map that mode's datum onto the reference datum; the
// reference pair's own set is the identity and is never stored. Ext maps the reference datum
// onto the camera.
enum class SetId : uint8_t { AB = 0, AC = 1, BC = 2, A = 3, B = 4, C = 5, ABC = 6, Ext = 7, kCount = 8 };
constexpr int kSetCount = static_cast<int>(SetId::kCount);

enum class PhaseSource : uint8_t {
  Time = 0,              // u = omega0 (t - t0)          (Wang et al. eq. 1)
  ArgumentOfLatitude = 1 // u from the GPS ECEF state     (does not drift with the period)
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
// The mode set of a pair (the reference pair's set is the identity and never present), and of a
// single head.
constexpr SetId setOf(Pair p) { return static_cast<SetId>(static_cast<uint8_t>(p)); }
constexpr SetId setOf(Head h) { return static_cast<SetId>(static_cast<uint8_t>(SetId::A) + static_cast<uint8_t>(h)); }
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
constexpr size_t kMaxTableImageSize = 64 + 8 * 3 * (1 + 2 * 8) * 4 + 4;  // 1,700: encoder bound (8 sets)
// The largest image that can validate: the reference pair's set is never present (BadSetMask),
// so at most 7 sets: 64 + 7 * 204 + 4 = 1,496 octets. The board's buffers (uplink, store) hold
// this much; the uplink refuses a longer image_length at LOAD (docs/icd/telecommands.md).
constexpr size_t kMaxValidTableImageSize = 64 + 7 * 3 * (1 + 2 * 8) * 4 + 4;  // 1,496

// Resumable check (and optional decode) of an image in bounded steps: the one implementation of
// the table checks. validateTable and decodeTable run it to completion; the uplink's VALIDATE
// runs one step per cycle (docs/design/uplink.md, "Bounded slices"). Steps, in the order of
// docs/icd/coefficient-table.md's checks:
//   1 step      header: TooShort, BadMagic, BadVersion, LengthMismatch, BadHarmonicCount,
//               LengthMismatch (M and mask)
//   ceil((length - 4) / kCrcSliceOctets) steps   CRC-32 (BadCrc at the last one)
//   1 step      ReservedNonZero, BadReference, BadPhaseSource, BadSetMask, BadWindow, the header's
//               f64 NotFinite; BadPhaseParameters / BadCoverage found here are reported after
//               the body's NotFinite scan, as the order requires (decode: the header fields)
//   per present set, 1 step per axis (1 + 2M coefficients): NotFinite (ends the check at
//               once), CoefficientRange (remembered, reported after the whole body); decode:
//               the axis; with a decode target, 1 more step per absent set (zeroed)
// The image must stay unchanged between start() and the last step (the uplink's buffer is frozen
// while a VALIDATE runs). Every step is bounded: at most kCrcSliceOctets octets of CRC, or one
// axis of at most 17 coefficients.
constexpr size_t kCrcSliceOctets = config::kSliceOctets;

class TableChecker {
 public:
  // Upper bound of steps for any image (validateTable's loop bound).
  static constexpr int kMaxSteps = 2 + static_cast<int>((kMaxTableImageSize + kCrcSliceOctets - 1) / kCrcSliceOctets) +
                                   kSetCount * (kAxisCount + 1);

  TableChecker();
  // Starts over on image[0, length). decode_into (may be null): filled as the steps go; it holds
  // the decoded table (bit for bit what decodeTable gives) once status() is Ok, and is garbage
  // otherwise.
  void start(const uint8_t* image, size_t length, CoefficientTable* decode_into);
  // One bounded step. Returns true when the check has finished (now or before).
  bool step();
  bool done() const { return stage_ == Stage::Done; }
  TableStatus status() const { return status_; }  // meaningful once done()
  // Once done() with Ok: the image's table_id, and the CRC-32 of the whole image (trailer
  // included: the uplink's "unchanged since validation" reference).
  uint16_t tableId() const { return table_id_; }
  uint32_t imageCrc() const { return crc32Final(crc_); }
  int stepsTaken() const { return steps_; }

 private:
  enum class Stage : uint8_t { Header, Crc, Fields, Body, Done };
  void finish(TableStatus s) {
    status_ = s;
    stage_ = Stage::Done;
  }
  const uint8_t* image_;
  CoefficientTable* out_;
  uint32_t crc_;        // CRC-32 register over image[0, pos_)
  uint32_t length_;
  uint32_t pos_;        // Crc: next octet; Body: offset of the next present axis
  uint16_t table_id_;
  int16_t steps_;
  Stage stage_;
  TableStatus status_;
  TableStatus deferred_;  // BadPhaseParameters / BadCoverage, reported after the body's NotFinite
  bool range_failed_;     // CoefficientRange, reported last
  uint8_t harmonics_;
  uint8_t set_mask_;
  uint8_t set_;           // Body: set and axis of the next step
  uint8_t axis_;
};

// Resumable encoder (the uplink's DUMP of the active table, one step per cycle): 1 step header,
// 1 step per present axis, then ceil((size - 4) / kCrcSliceOctets) CRC steps, the last one
// writing the trailer. encodeTable runs it to completion. The table must stay unchanged until
// done().
class TableEncoder {
 public:
  TableEncoder();
  // Returns the image size, 0 if cap is too small or harmonics > kMaxHarmonics (nothing to do).
  size_t start(const CoefficientTable& table, uint8_t* buf, size_t cap);
  bool step();  // true when the image is complete
  bool done() const { return size_ == 0u || pos_ >= size_; }
  size_t size() const { return size_; }

 private:
  const CoefficientTable* table_;
  uint8_t* buf_;
  uint32_t crc_;
  uint16_t size_;
  uint16_t body_end_;  // offset of the trailer
  uint16_t pos_;       // next octet to write (header/body) or to feed to the CRC
  uint16_t crc_pos_;
  uint8_t set_;
  uint8_t axis_;
  bool header_done_;
};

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

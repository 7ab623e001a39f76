// Coefficient-table image v2: the one encoder and the one decoder/validator.
// Byte layout and validation order: docs/icd/coefficient-table.md. Requirements: docs/design/table.md.
//
// Endianness: every multi-byte field is assembled with shifts, so the code is independent of the
// host byte order. A double (header) or float (body coefficient) is moved through its IEEE-754 bit
// pattern (memcpy into uint64_t / uint32_t), which assumes only that the floating type and the
// integer of its width share one byte order (true on every target we fly or test: x86-64, ARM,
// PowerPC, big- or little-endian).
#include "table/table.hpp"

#include <cstring>
#include <limits>

#include "table/crc32.hpp"

#include "common/portability.hpp"

namespace lfe {

static_assert(std::numeric_limits<double>::is_iec559, "IEEE-754 binary64 required");
static_assert(std::numeric_limits<float>::is_iec559, "IEEE-754 binary32 required");
static_assert(sizeof(double) == sizeof(uint64_t), "double must be 64 bits");
static_assert(sizeof(Coefficient) == kCoefficientSize && sizeof(Coefficient) == sizeof(uint32_t),
              "a coefficient is a 32-bit binary32");
static_assert(kMaxTableImageSize == kTableHeaderSize + static_cast<size_t>(kSetCount) * kAxisCount *
                                                           (1u + 2u * kMaxHarmonics) * kCoefficientSize +
                                       kTableCrcSize,
              "kMaxTableImageSize must match the layout (M = 8, 8 sets, f32 body)");

namespace {

// Header offsets (docs/icd/coefficient-table.md, table "Header").
constexpr size_t kOffMagic = 0;          // 4 x ASCII "LFET"
constexpr size_t kOffVersion = 4;        // u16
constexpr size_t kOffTableId = 6;        // u16
constexpr size_t kOffLength = 8;         // u32
constexpr size_t kOffCreated = 12;       // u32
constexpr size_t kOffValidFrom = 16;     // u32
constexpr size_t kOffValidUntil = 20;    // u32
constexpr size_t kOffReference = 24;     // u8
constexpr size_t kOffPhaseSource = 25;   // u8
constexpr size_t kOffHarmonics = 26;     // u8
constexpr size_t kOffSetMask = 27;       // u8
constexpr size_t kOffReserved = 28;      // 4 x u8, all 0
constexpr size_t kReservedSize = 4;
constexpr size_t kOffT0 = 32;            // f64
constexpr size_t kOffOmega0 = 40;        // f64
constexpr size_t kOffCoverStart = 48;    // f64
constexpr size_t kOffCoverLength = 56;   // f64
static_assert(kOffCoverLength + 8u == kTableHeaderSize, "header layout");
static_assert(kOffReserved + kReservedSize == kOffT0, "header layout");

// The double nearest 2 pi (0x401921FB54442D18), written as a literal: no libm on board.
constexpr double kTwoPi = 6.283185307179586;

constexpr uint64_t kExponentMask = 0x7FF0000000000000ULL;
constexpr uint32_t kExponentMask32 = 0x7F800000u;

uint16_t getU16(const uint8_t* p) {
  return static_cast<uint16_t>((static_cast<unsigned>(p[0]) << 8) | static_cast<unsigned>(p[1]));
}

uint32_t getU32(const uint8_t* p) {
  return (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
         (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]);
}

uint64_t getU64(const uint8_t* p) {
  return (static_cast<uint64_t>(getU32(p)) << 32) | static_cast<uint64_t>(getU32(p + 4));
}

void putU16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v >> 8);
  p[1] = static_cast<uint8_t>(v & 0xFFu);
}

void putU32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v >> 24);
  p[1] = static_cast<uint8_t>((v >> 16) & 0xFFu);
  p[2] = static_cast<uint8_t>((v >> 8) & 0xFFu);
  p[3] = static_cast<uint8_t>(v & 0xFFu);
}

void putU64(uint8_t* p, uint64_t v) {
  putU32(p, static_cast<uint32_t>(v >> 32));
  putU32(p + 4, static_cast<uint32_t>(v & 0xFFFFFFFFULL));
}

// An IEEE-754 value as the unsigned integer of its width and back (memcpy: no type punning).
template <typename To, typename From>
To bitCast(From from) {
  static_assert(sizeof(To) == sizeof(From), "bitCast between types of one width");
  To to{};
  std::memcpy(&to, &from, sizeof to);
  return to;
}

uint64_t bitsOf(double d) { return bitCast<uint64_t>(d); }

double doubleOf(uint64_t u) { return bitCast<double>(u); }

void putF64(uint8_t* p, double d) { putU64(p, bitsOf(d)); }

void putF32(uint8_t* p, Coefficient f) { putU32(p, bitCast<uint32_t>(f)); }

Coefficient getF32(const uint8_t* p) { return bitCast<Coefficient>(getU32(p)); }

bool isFiniteBits(uint64_t u) { return (u & kExponentMask) != kExponentMask; }

bool isFiniteBits32(uint32_t u) { return (u & kExponentMask32) != kExponentMask32; }

double absOf(double x) { return x < 0.0 ? -x : x; }

bool present(uint8_t mask, int set) {
  return ((static_cast<unsigned>(mask) >> static_cast<unsigned>(set)) & 1u) != 0u;
}

// Reads one f64 from the image, stores it, and clears *finite if it is NaN or infinite.
double readF64(const uint8_t* p, bool& finite) {
  const uint64_t u = getU64(p);
  if (!isFiniteBits(u)) {
    finite = false;
  }
  return doubleOf(u);
}

}  // namespace

size_t tableImageSize(int harmonics, int n_sets) {
  if (harmonics < 0 || harmonics > kMaxHarmonics || n_sets < 0 || n_sets > kSetCount) {
    return 0;
  }
  const size_t values_per_set =
      static_cast<size_t>(kAxisCount) * (1u + 2u * static_cast<size_t>(harmonics));
  return kTableHeaderSize + static_cast<size_t>(n_sets) * values_per_set * kCoefficientSize + kTableCrcSize;
}

TableStatus validateTable(const uint8_t* image, size_t length, uint16_t* table_id) {
  // 1. TooShort: not even a header and a CRC.
  if (image == nullptr || length < kTableHeaderSize + kTableCrcSize) {
    return TableStatus::TooShort;
  }
  // 2. BadMagic, 3. BadVersion.
  if (getU32(image + kOffMagic) != kTableMagic) {
    return TableStatus::BadMagic;
  }
  if (getU16(image + kOffVersion) != kTableFormatVersion) {
    return TableStatus::BadVersion;
  }
  // 4. LengthMismatch: the length field against the bytes received.
  const uint32_t image_length = getU32(image + kOffLength);
  if (static_cast<size_t>(image_length) != length) {
    return TableStatus::LengthMismatch;
  }
  // 5. BadHarmonicCount.
  const uint8_t harmonics = image[kOffHarmonics];
  if (harmonics > kMaxHarmonics) {
    return TableStatus::BadHarmonicCount;
  }
  // 6. LengthMismatch: the length against what M and the set mask imply.
  const uint8_t set_mask = image[kOffSetMask];
  if (tableImageSize(harmonics, setCount(set_mask)) != length) {
    return TableStatus::LengthMismatch;
  }
  // 7. BadCrc: CRC-32 over every byte before the trailer.
  const size_t crc_offset = length - kTableCrcSize;
  if (crc32(image, crc_offset) != getU32(image + crc_offset)) {
    return TableStatus::BadCrc;
  }
  // 8. ReservedNonZero.
  for (size_t i = 0; i < kReservedSize; ++i) {
    if (image[kOffReserved + i] != 0u) {
      return TableStatus::ReservedNonZero;
    }
  }
  // 9. BadReference, 10. BadPhaseSource.
  const uint8_t reference = image[kOffReference];
  if (reference > static_cast<uint8_t>(Pair::BC)) {
    return TableStatus::BadReference;
  }
  const uint8_t phase_source = image[kOffPhaseSource];
  if (phase_source > static_cast<uint8_t>(PhaseSource::ArgumentOfLatitude)) {
    return TableStatus::BadPhaseSource;
  }
  // 11. BadSetMask: the reference pair's own set is the identity and is never stored.
  const Pair ref = static_cast<Pair>(reference);
  if ((set_mask & setBit(setOf(ref))) != 0u) {
    return TableStatus::BadSetMask;
  }
  // 12. BadWindow.
  const uint32_t valid_from = getU32(image + kOffValidFrom);
  const uint32_t valid_until = getU32(image + kOffValidUntil);
  if (valid_until <= valid_from) {
    return TableStatus::BadWindow;
  }

  // 13. NotFinite: any f64 of the header or f32 of the body (the body is f32 only).
  bool finite = true;
  const double t0 = readF64(image + kOffT0, finite);
  const double omega0 = readF64(image + kOffOmega0, finite);
  const double cover_start = readF64(image + kOffCoverStart, finite);
  const double cover_length = readF64(image + kOffCoverLength, finite);
  for (size_t off = kTableHeaderSize; off < crc_offset; off += kCoefficientSize) {
    if (!isFiniteBits32(getU32(image + off))) {
      finite = false;
    }
  }
  if (!finite) {
    return TableStatus::NotFinite;
  }
  // 14. BadPhaseParameters.
  if (static_cast<PhaseSource>(phase_source) == PhaseSource::Time) {
    if (!(t0 >= 0.0) || !(omega0 > 0.0) || !(omega0 <= kMaxOmega0RadS)) {
      return TableStatus::BadPhaseParameters;
    }
  } else {
    // Argument of latitude: both fields are +0.0 exactly (all eight bytes 00).
    if (bitsOf(t0) != 0u || bitsOf(omega0) != 0u) {
      return TableStatus::BadPhaseParameters;
    }
  }
  // 15. BadCoverage: start in [0, 2 pi), length in (0, 2 pi].
  if (!(cover_start >= 0.0) || !(cover_start < kTwoPi) || !(cover_length > 0.0) ||
      !(cover_length <= kTwoPi)) {
    return TableStatus::BadCoverage;
  }
  // 16. CoefficientRange: per present set and axis, |a0| + sum_n (|a_n| + |b_n|), each f32
  // widened to double (exact) and summed in double in wire order (the body holds the present
  // sets' axes one after the other, 1 + 2M f32 each), must not exceed kMaxAxisSumArcsec.
  const size_t axis_values = 1u + 2u * static_cast<size_t>(harmonics);
  for (size_t off = kTableHeaderSize; off < crc_offset; off += kCoefficientSize * axis_values) {
    double sum = 0.0;
    for (size_t k = 0; k < axis_values; ++k) {
      sum += absOf(static_cast<double>(getF32(image + off + kCoefficientSize * k)));
    }
    if (sum > kMaxAxisSumArcsec) {
      return TableStatus::CoefficientRange;
    }
  }
  if (table_id != nullptr) {
    *table_id = getU16(image + kOffTableId);
  }
  return TableStatus::Ok;
}

TableStatus decodeTable(const uint8_t* image, size_t length, CoefficientTable& out) {
  const TableStatus status = validateTable(image, length, nullptr);
  if (status != TableStatus::Ok) {
    return status;
  }
  // Fill the decoded form (absent sets and harmonics beyond M stay +0.0).
  const uint8_t harmonics = image[kOffHarmonics];
  const uint8_t set_mask = image[kOffSetMask];
  // All-zero bits are +0.0 in IEEE 754 (every target of this code), and the padding is zeroed too.
  // cppcheck-suppress memsetClassFloat
  std::memset(&out, 0, sizeof out);
  out.table_id = getU16(image + kOffTableId);
  out.created_gps_s = getU32(image + kOffCreated);
  out.valid_from_gps_s = getU32(image + kOffValidFrom);
  out.valid_until_gps_s = getU32(image + kOffValidUntil);
  out.reference = static_cast<Pair>(image[kOffReference]);
  out.phase_source = static_cast<PhaseSource>(image[kOffPhaseSource]);
  out.harmonics = harmonics;
  out.set_mask = set_mask;
  out.t0_gps_s = doubleOf(getU64(image + kOffT0));
  out.omega0_rad_s = doubleOf(getU64(image + kOffOmega0));
  out.ext_cover_start_rad = doubleOf(getU64(image + kOffCoverStart));
  out.ext_cover_length_rad = doubleOf(getU64(image + kOffCoverLength));
  size_t off = kTableHeaderSize;
  for (int s = 0; s < kSetCount; ++s) {
    if (!present(set_mask, s)) {
      continue;
    }
    for (int ax = 0; ax < kAxisCount; ++ax) {
      AxisCoefficients& c = out.sets[s].axis[ax];
      c.a0_arcsec = getF32(image + off);
      off += kCoefficientSize;
      for (int n = 0; n < static_cast<int>(harmonics); ++n) {
        c.a_arcsec[n] = getF32(image + off);
        off += kCoefficientSize;
        c.b_arcsec[n] = getF32(image + off);
        off += kCoefficientSize;
      }
    }
  }
  return TableStatus::Ok;
}

size_t encodeTable(const CoefficientTable& table, uint8_t* buf, size_t cap) {
  if (buf == nullptr || table.harmonics > kMaxHarmonics) {
    return 0;
  }
  const int harmonics = static_cast<int>(table.harmonics);
  const size_t size = tableImageSize(harmonics, setCount(table.set_mask));
  if (size == 0u || cap < size) {
    return 0;
  }
  // Header. Enumerations and times are written as given (no validation here: decodeTable is
  // the one validator, and tests build invalid images through this encoder).
  putU32(buf + kOffMagic, kTableMagic);
  putU16(buf + kOffVersion, kTableFormatVersion);
  putU16(buf + kOffTableId, table.table_id);
  putU32(buf + kOffLength, static_cast<uint32_t>(size));
  putU32(buf + kOffCreated, table.created_gps_s);
  putU32(buf + kOffValidFrom, table.valid_from_gps_s);
  putU32(buf + kOffValidUntil, table.valid_until_gps_s);
  buf[kOffReference] = static_cast<uint8_t>(table.reference);
  buf[kOffPhaseSource] = static_cast<uint8_t>(table.phase_source);
  buf[kOffHarmonics] = table.harmonics;
  buf[kOffSetMask] = table.set_mask;
  for (size_t i = 0; i < kReservedSize; ++i) {
    buf[kOffReserved + i] = 0u;
  }
  putF64(buf + kOffT0, table.t0_gps_s);
  putF64(buf + kOffOmega0, table.omega0_rad_s);
  putF64(buf + kOffCoverStart, table.ext_cover_start_rad);
  putF64(buf + kOffCoverLength, table.ext_cover_length_rad);
  // Body: present sets in SetId order; per set yaw, roll, pitch; per axis a0, a1, b1, ..., aM, bM.
  size_t off = kTableHeaderSize;
  for (int s = 0; s < kSetCount; ++s) {
    if (!present(table.set_mask, s)) {
      continue;
    }
    for (int ax = 0; ax < kAxisCount; ++ax) {
      const AxisCoefficients& c = table.sets[s].axis[ax];
      putF32(buf + off, c.a0_arcsec);
      off += kCoefficientSize;
      for (int n = 0; n < harmonics; ++n) {
        putF32(buf + off, c.a_arcsec[n]);
        off += kCoefficientSize;
        putF32(buf + off, c.b_arcsec[n]);
        off += kCoefficientSize;
      }
    }
  }
  // Trailer: CRC-32 over all preceding bytes.
  putU32(buf + off, crc32(buf, off));
  return size;
}

const char* tableStatusName(TableStatus s) {
  switch (s) {
    case TableStatus::Ok: return "ok";
    case TableStatus::TooShort: return "too_short";
    case TableStatus::BadMagic: return "bad_magic";
    case TableStatus::BadVersion: return "bad_version";
    case TableStatus::LengthMismatch: return "length_mismatch";
    case TableStatus::BadCrc: return "bad_crc";
    case TableStatus::BadReference: return "bad_reference";
    case TableStatus::BadPhaseSource: return "bad_phase_source";
    case TableStatus::BadHarmonicCount: return "bad_harmonic_count";
    case TableStatus::BadPhaseParameters: return "bad_phase_parameters";
    case TableStatus::BadWindow: return "bad_window";
    case TableStatus::BadCoverage: return "bad_coverage";
    case TableStatus::NotFinite: return "not_finite";
    case TableStatus::CoefficientRange: return "coefficient_range";
    case TableStatus::BadSetMask: return "bad_set_mask";
    case TableStatus::ReservedNonZero: return "reserved_non_zero";
    case TableStatus::kCount: break;
  }
  return "unknown";
}

}  // namespace lfe

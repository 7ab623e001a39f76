// Coefficient-table image v2: the one encoder and the one decoder/validator.
// Byte layout and validation order: docs/icd/coefficient-table.md. Requirements: docs/design/table.md.
//
// Endianness: every multi-byte field is assembled with shifts, so the code is independent of the
// host byte order. A double (header) or float (body coefficient) is moved through its IEEE-754 bit
// pattern (memcpy into uint64_t / uint32_t), which assumes only that the floating type and the
// integer of its width share one byte order (true on every target we fly or test: x86-64, ARM,
// PowerPC, big- or little-endian).
#include "table/table.hpp"

#include <cstddef>
#include <cstring>
#include <limits>

#include "math/trig.hpp"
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

namespace {

// One axis of the body at p (1 + 2M f32 in wire order a0, a1, b1, ..., aM, bM): the NotFinite
// and CoefficientRange checks (|a0| + sum_n (|a_n| + |b_n|), each f32 widened to double (exact)
// and summed in double in wire order, must not exceed kMaxAxisSumArcsec), and the decode into
// out if given (harmonics beyond M +0.0). Returns false if a value is NaN or infinite (out is
// then incomplete); in_range receives the range check.
bool checkAxis(const uint8_t* p, unsigned harmonics, AxisCoefficients* out, bool& in_range) {
  const uint32_t a0 = getU32(p);
  if (!isFiniteBits32(a0)) return false;
  double sum = absOf(static_cast<double>(bitCast<Coefficient>(a0)));
  if (out != nullptr) out->a0_arcsec = bitCast<Coefficient>(a0);
  for (unsigned n = 0; n < harmonics; ++n) {
    const uint32_t a = getU32(p + kCoefficientSize * (1u + 2u * n));
    const uint32_t b = getU32(p + kCoefficientSize * (2u + 2u * n));
    if (!isFiniteBits32(a) || !isFiniteBits32(b)) return false;
    sum += absOf(static_cast<double>(bitCast<Coefficient>(a)));
    sum += absOf(static_cast<double>(bitCast<Coefficient>(b)));
    if (out != nullptr) {
      out->a_arcsec[n] = bitCast<Coefficient>(a);
      out->b_arcsec[n] = bitCast<Coefficient>(b);
    }
  }
  if (out != nullptr) {
    for (unsigned n = harmonics; n < static_cast<unsigned>(kMaxHarmonics); ++n) {
      out->a_arcsec[n] = 0.0f;
      out->b_arcsec[n] = 0.0f;
    }
  }
  in_range = !(sum > kMaxAxisSumArcsec);
  return true;
}

// The header fields of the decoded form (sets untouched); padding zeroed, so that a table decoded
// step by step is bit for bit decodeTable's.
void decodeHeader(const uint8_t* image, CoefficientTable& out) {
  // All-zero bits are +0.0 in IEEE 754 (every target of this code).
  // cppcheck-suppress memsetClassFloat
  std::memset(&out, 0, offsetof(CoefficientTable, sets));
  out.table_id = getU16(image + kOffTableId);
  out.created_gps_s = getU32(image + kOffCreated);
  out.valid_from_gps_s = getU32(image + kOffValidFrom);
  out.valid_until_gps_s = getU32(image + kOffValidUntil);
  out.reference = static_cast<Pair>(image[kOffReference]);
  out.phase_source = static_cast<PhaseSource>(image[kOffPhaseSource]);
  out.harmonics = image[kOffHarmonics];
  out.set_mask = image[kOffSetMask];
  out.t0_gps_s = doubleOf(getU64(image + kOffT0));
  out.omega0_rad_s = doubleOf(getU64(image + kOffOmega0));
  out.ext_cover_start_rad = doubleOf(getU64(image + kOffCoverStart));
  out.ext_cover_length_rad = doubleOf(getU64(image + kOffCoverLength));
}

static_assert(offsetof(CoefficientTable, sets) + sizeof(CoefficientTable::sets) == sizeof(CoefficientTable),
              "no trailing padding after the sets (a decoded table is fully written)");

}  // namespace

TableChecker::TableChecker()
    : image_(nullptr),
      out_(nullptr),
      crc_(kCrc32Init),
      length_(0),
      pos_(0),
      table_id_(0),
      steps_(0),
      stage_(Stage::Done),
      status_(TableStatus::TooShort),
      deferred_(TableStatus::Ok),
      range_failed_(false),
      harmonics_(0),
      set_mask_(0),
      set_(0),
      axis_(0) {}

void TableChecker::start(const uint8_t* image, size_t length, CoefficientTable* decode_into) {
  *this = TableChecker();
  image_ = image;
  out_ = decode_into;
  // Any length that passes the header step is <= kMaxTableImageSize; a longer one only needs to
  // stay longer (LengthMismatch / TooShort never depend on more than that).
  length_ = length > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<uint32_t>(length);
  stage_ = Stage::Header;
}

bool TableChecker::step() {
  if (stage_ == Stage::Done) return true;
  ++steps_;
  const uint8_t* image = image_;
  const size_t length = length_;
  switch (stage_) {
    case Stage::Header: {
      // 1. TooShort: not even a header and a CRC.
      if (image == nullptr || length < kTableHeaderSize + kTableCrcSize) {
        finish(TableStatus::TooShort);
        break;
      }
      // 2. BadMagic, 3. BadVersion.
      if (getU32(image + kOffMagic) != kTableMagic) {
        finish(TableStatus::BadMagic);
        break;
      }
      if (getU16(image + kOffVersion) != kTableFormatVersion) {
        finish(TableStatus::BadVersion);
        break;
      }
      // 4. LengthMismatch: the length field against the bytes received.
      if (static_cast<size_t>(getU32(image + kOffLength)) != length) {
        finish(TableStatus::LengthMismatch);
        break;
      }
      // 5. BadHarmonicCount.
      harmonics_ = image[kOffHarmonics];
      if (harmonics_ > kMaxHarmonics) {
        finish(TableStatus::BadHarmonicCount);
        break;
      }
      // 6. LengthMismatch: the length against what M and the set mask imply.
      set_mask_ = image[kOffSetMask];
      if (tableImageSize(harmonics_, setCount(set_mask_)) != length) {
        finish(TableStatus::LengthMismatch);
        break;
      }
      crc_ = kCrc32Init;
      pos_ = 0;
      stage_ = Stage::Crc;
      break;
    }
    case Stage::Crc: {
      // 7. BadCrc: CRC-32 over every byte before the trailer, kCrcSliceOctets per step.
      const size_t crc_offset = length - kTableCrcSize;
      const size_t n = crc_offset - pos_ < kCrcSliceOctets ? crc_offset - pos_ : kCrcSliceOctets;
      crc_ = crc32Update(crc_, image + pos_, n);
      pos_ += static_cast<uint32_t>(n);
      if (pos_ < crc_offset) break;
      if (crc32Final(crc_) != getU32(image + crc_offset)) {
        finish(TableStatus::BadCrc);
        break;
      }
      crc_ = crc32Update(crc_, image + crc_offset, kTableCrcSize);  // the whole image's CRC
      stage_ = Stage::Fields;
      break;
    }
    case Stage::Fields: {
      // 8. ReservedNonZero.
      bool reserved_zero = true;
      for (size_t i = 0; i < kReservedSize; ++i) reserved_zero = reserved_zero && image[kOffReserved + i] == 0u;
      if (!reserved_zero) {
        finish(TableStatus::ReservedNonZero);
        break;
      }
      // 9. BadReference, 10. BadPhaseSource.
      const uint8_t reference = image[kOffReference];
      if (reference > static_cast<uint8_t>(Pair::BC)) {
        finish(TableStatus::BadReference);
        break;
      }
      const uint8_t phase_source = image[kOffPhaseSource];
      if (phase_source > static_cast<uint8_t>(PhaseSource::ArgumentOfLatitude)) {
        finish(TableStatus::BadPhaseSource);
        break;
      }
      // 11. BadSetMask: the reference pair's own set is the identity and is never stored.
      if ((set_mask_ & setBit(setOf(static_cast<Pair>(reference)))) != 0u) {
        finish(TableStatus::BadSetMask);
        break;
      }
      // 12. BadWindow.
      if (getU32(image + kOffValidUntil) <= getU32(image + kOffValidFrom)) {
        finish(TableStatus::BadWindow);
        break;
      }
      // 13. NotFinite, the header's f64 (the body's follow, one axis per step).
      bool finite = true;
      const double t0 = readF64(image + kOffT0, finite);
      const double omega0 = readF64(image + kOffOmega0, finite);
      const double cover_start = readF64(image + kOffCoverStart, finite);
      const double cover_length = readF64(image + kOffCoverLength, finite);
      if (!finite) {
        finish(TableStatus::NotFinite);
        break;
      }
      // 14. BadPhaseParameters, 15. BadCoverage: decided now, reported after the body's NotFinite.
      deferred_ = TableStatus::Ok;
      if (static_cast<PhaseSource>(phase_source) == PhaseSource::Time) {
        if (!(t0 >= 0.0) || !(omega0 > 0.0) || !(omega0 <= kMaxOmega0RadS)) {
          deferred_ = TableStatus::BadPhaseParameters;
        }
      } else if (bitsOf(t0) != 0u || bitsOf(omega0) != 0u) {
        // Argument of latitude: both fields are +0.0 exactly (all eight bytes 00).
        deferred_ = TableStatus::BadPhaseParameters;
      }
      if (deferred_ == TableStatus::Ok &&
          (!(cover_start >= 0.0) || !(cover_start < math::kTwoPi) || !(cover_length > 0.0) ||
           !(cover_length <= math::kTwoPi))) {
        deferred_ = TableStatus::BadCoverage;  // start in [0, 2 pi), length in (0, 2 pi]
      }
      if (out_ != nullptr) decodeHeader(image, *out_);
      pos_ = static_cast<uint32_t>(kTableHeaderSize);
      set_ = 0;
      axis_ = 0;
      stage_ = Stage::Body;
      break;
    }
    case Stage::Body: {
      if (!present(set_mask_, set_)) {  // only reached with a decode target
        // All-zero bits are +0.0 in IEEE 754 (every target of this code).
        // cppcheck-suppress memsetClassFloat
        std::memset(&out_->sets[set_], 0, sizeof out_->sets[set_]);
        ++set_;
        break;
      }
      // 13. NotFinite (the body), 16. CoefficientRange: one axis.
      bool in_range = true;
      AxisCoefficients* axis = out_ != nullptr ? &out_->sets[set_].axis[axis_] : nullptr;
      if (!checkAxis(image + pos_, harmonics_, axis, in_range)) {
        finish(TableStatus::NotFinite);
        break;
      }
      range_failed_ = range_failed_ || !in_range;
      pos_ += static_cast<uint32_t>(kCoefficientSize * (1u + 2u * harmonics_));
      if (++axis_ == kAxisCount) {
        axis_ = 0;
        ++set_;
      }
      break;
    }
    case Stage::Done:
      break;
  }
  if (stage_ == Stage::Body) {
    // Absent sets need no step without a decode target; after the last set the check ends here.
    while (out_ == nullptr && set_ < kSetCount && !present(set_mask_, set_)) ++set_;
    if (set_ >= kSetCount) {
      table_id_ = getU16(image + kOffTableId);
      finish(deferred_ != TableStatus::Ok ? deferred_
             : range_failed_              ? TableStatus::CoefficientRange
                                          : TableStatus::Ok);
    }
  }
  return stage_ == Stage::Done;
}

TableStatus validateTable(const uint8_t* image, size_t length, uint16_t* table_id) {
  TableChecker checker;
  checker.start(image, length, nullptr);
  for (int i = 0; i < TableChecker::kMaxSteps && !checker.step(); ++i) {
  }
  const TableStatus status = checker.done() ? checker.status() : TableStatus::TooShort;
  if (status == TableStatus::Ok && table_id != nullptr) {
    *table_id = checker.tableId();
  }
  return status;
}

TableStatus decodeTable(const uint8_t* image, size_t length, CoefficientTable& out) {
  // Checked first without touching out (unchanged on a failure), then the same steps decoding.
  TableStatus status = validateTable(image, length, nullptr);
  if (status != TableStatus::Ok) {
    return status;
  }
  TableChecker checker;
  checker.start(image, length, &out);
  for (int i = 0; i < TableChecker::kMaxSteps && !checker.step(); ++i) {
  }
  return checker.status();
}

namespace {

void encodeHeader(const CoefficientTable& table, size_t size, uint8_t* buf) {
  // Enumerations and times are written as given (no validation here: the checker is the one
  // validator, and tests build invalid images through this encoder).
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
}

// One axis: a0, a1, b1, ..., aM, bM. Returns the octets written.
size_t encodeAxis(const AxisCoefficients& c, unsigned harmonics, uint8_t* p) {
  putF32(p, c.a0_arcsec);
  for (unsigned n = 0; n < harmonics; ++n) {
    putF32(p + kCoefficientSize * (1u + 2u * n), c.a_arcsec[n]);
    putF32(p + kCoefficientSize * (2u + 2u * n), c.b_arcsec[n]);
  }
  return kCoefficientSize * (1u + 2u * harmonics);
}

}  // namespace

TableEncoder::TableEncoder()
    : table_(nullptr), buf_(nullptr), crc_(kCrc32Init), size_(0), body_end_(0), pos_(0), crc_pos_(0),
      set_(0), axis_(0), header_done_(false) {}

size_t TableEncoder::start(const CoefficientTable& table, uint8_t* buf, size_t cap) {
  *this = TableEncoder();
  if (buf == nullptr || table.harmonics > kMaxHarmonics) {
    return 0;
  }
  const size_t image_size = tableImageSize(static_cast<int>(table.harmonics), setCount(table.set_mask));
  if (image_size == 0u || cap < image_size) {
    return 0;
  }
  table_ = &table;
  buf_ = buf;
  size_ = static_cast<uint16_t>(image_size);
  body_end_ = static_cast<uint16_t>(image_size - kTableCrcSize);
  return image_size;
}

bool TableEncoder::step() {
  if (done()) return true;
  const CoefficientTable& t = *table_;
  if (!header_done_) {
    encodeHeader(t, size_, buf_);
    header_done_ = true;
    pos_ = static_cast<uint16_t>(kTableHeaderSize);
  } else if (set_ < kSetCount) {
    // Body: present sets in SetId order; per set yaw, roll, pitch.
    pos_ = static_cast<uint16_t>(pos_ + encodeAxis(t.sets[set_].axis[axis_], t.harmonics, buf_ + pos_));
    if (++axis_ == kAxisCount) {
      axis_ = 0;
      ++set_;
    }
  } else {
    // Trailer: CRC-32 over all preceding bytes, kCrcSliceOctets per step.
    const size_t left = static_cast<size_t>(body_end_) - crc_pos_;
    const size_t n = left < kCrcSliceOctets ? left : kCrcSliceOctets;
    crc_ = crc32Update(crc_, buf_ + crc_pos_, n);
    crc_pos_ = static_cast<uint16_t>(crc_pos_ + n);
    if (crc_pos_ >= body_end_) {
      putU32(buf_ + body_end_, crc32Final(crc_));
      pos_ = size_;
    }
  }
  while (set_ < kSetCount && !present(t.set_mask, set_)) ++set_;
  return done();
}

size_t encodeTable(const CoefficientTable& table, uint8_t* buf, size_t cap) {
  TableEncoder encoder;
  const size_t size = encoder.start(table, buf, cap);
  for (int i = 0; size != 0u && i < TableChecker::kMaxSteps && !encoder.step(); ++i) {
  }
  return encoder.done() ? size : 0u;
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

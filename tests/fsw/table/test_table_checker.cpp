// The resumable TableChecker (fsw/table/table.hpp) against an independent expectation: the
// monolithic validator as it was before the checker existed (copied verbatim below from commit
// f108d22, helpers included), for every single-bit corruption of the largest valid image and for
// corrupt fields with a good CRC; run at once (validateTable), step by step with a decode target
// (the uplink's VALIDATE, one step per cycle), and the decoded result against decodeTable.
// Requirements: docs/design/table.md (TBL-016), docs/design/uplink.md (UPL-019).
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "table/crc32.hpp"
#include "table/table.hpp"

#include <CppUTest/TestHarness.h>

using namespace lfe;

namespace {

using Image = std::vector<uint8_t>;

// ---- the reference: validateTable of f108d22, verbatim (only renamed) ----
constexpr size_t kOffMagic = 0, kOffVersion = 4, kOffTableId = 6, kOffLength = 8, kOffValidFrom = 16,
                 kOffValidUntil = 20, kOffReference = 24, kOffPhaseSource = 25, kOffHarmonics = 26,
                 kOffSetMask = 27, kOffReserved = 28, kReservedSize = 4, kOffT0 = 32, kOffOmega0 = 40,
                 kOffCoverStart = 48, kOffCoverLength = 56;
constexpr double kTwoPi = 6.283185307179586;
constexpr uint64_t kExponentMask = 0x7FF0000000000000ull;
constexpr uint32_t kExponentMask32 = 0x7F800000u;
uint16_t getU16(const uint8_t* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }
uint32_t getU32(const uint8_t* p) {
  return (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
         (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]);
}
uint64_t getU64(const uint8_t* p) { return (static_cast<uint64_t>(getU32(p)) << 32) | getU32(p + 4); }
uint64_t bitsOf(double d) { uint64_t u; std::memcpy(&u, &d, 8); return u; }
double doubleOf(uint64_t u) { double d; std::memcpy(&d, &u, 8); return d; }
Coefficient getF32(const uint8_t* p) { const uint32_t u = getU32(p); Coefficient f; std::memcpy(&f, &u, 4); return f; }
bool isFiniteBits(uint64_t u) { return (u & kExponentMask) != kExponentMask; }
bool isFiniteBits32(uint32_t u) { return (u & kExponentMask32) != kExponentMask32; }
double absOf(double x) { return x < 0.0 ? -x : x; }
double readF64(const uint8_t* p, bool& finite) {
  const uint64_t u = getU64(p);
  if (!isFiniteBits(u)) finite = false;
  return doubleOf(u);
}

TableStatus referenceValidate(const uint8_t* image, size_t length, uint16_t* table_id) {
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

// ---- the checker under test ----
TableStatus sliced(const Image& img, CoefficientTable* out, int* steps = nullptr) {
  TableChecker c;
  c.start(img.data(), img.size(), out);
  int n = 0;
  while (!c.step()) {
    ++n;
    if (n > TableChecker::kMaxSteps) FAIL("checker does not finish");
  }
  if (steps != nullptr) *steps = n + 1;
  LONGS_EQUAL(n + 1, c.stepsTaken());
  return c.status();
}

#define STATUS_EQUAL(expected, actual) STRCMP_EQUAL(tableStatusName(expected), tableStatusName(actual))

void putU32(Image& img, size_t off, uint32_t v) {
  for (int i = 0; i < 4; ++i) img[off + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (24 - 8 * i));
}
void reseal(Image& img) {
  const size_t n = img.size() - kTableCrcSize;
  putU32(img, n, crc32(img.data(), n));
}

// All three agree on img; the sliced decode equals decodeTable's octet for octet when Ok.
void checkAgree(const Image& img, const char* what) {
  const TableStatus expected = referenceValidate(img.data(), img.size(), nullptr);
  STRCMP_EQUAL_TEXT(tableStatusName(expected), tableStatusName(validateTable(img.data(), img.size(), nullptr)), what);
  CoefficientTable standby;
  std::memset(&standby, 0xA5, sizeof standby);  // garbage before: every octet must be written
  STRCMP_EQUAL_TEXT(tableStatusName(expected), tableStatusName(sliced(img, &standby)), what);
  STRCMP_EQUAL_TEXT(tableStatusName(expected), tableStatusName(sliced(img, nullptr)), what);
  if (expected == TableStatus::Ok) {
    CoefficientTable decoded;
    std::memset(&decoded, 0x5A, sizeof decoded);
    CHECK(decodeTable(img.data(), img.size(), decoded) == TableStatus::Ok);
    CHECK_TEXT(std::memcmp(&decoded, &standby, sizeof decoded) == 0, what);
  }
}

// A valid AoL table (reference BC), M harmonics, the given sets, small coefficients.
Image makeImage(int harmonics, uint8_t mask) {
  CoefficientTable t;
  std::memset(&t, 0, sizeof t);
  t.table_id = 77;
  t.valid_from_gps_s = 1400000000u;
  t.valid_until_gps_s = 1402592000u;
  t.reference = Pair::BC;
  t.phase_source = PhaseSource::ArgumentOfLatitude;
  t.harmonics = static_cast<uint8_t>(harmonics);
  t.set_mask = mask;
  t.ext_cover_start_rad = 0.5;
  t.ext_cover_length_rad = 2.0;
  uint32_t s = 99u;
  for (int k = 0; k < kSetCount; ++k) {
    for (int ax = 0; ax < kAxisCount; ++ax) {
      AxisCoefficients& c = t.sets[k].axis[ax];
      s = s * 1103515245u + 12345u;
      c.a0_arcsec = static_cast<float>(static_cast<int>(s >> 16) % 4000) / 100.0f - 20.0f;
      for (int n = 0; n < harmonics; ++n) {
        s = s * 1103515245u + 12345u;
        c.a_arcsec[n] = static_cast<float>(static_cast<int>(s >> 16) % 2000) / 100.0f;
        c.b_arcsec[n] = -static_cast<float>(static_cast<int>(s >> 16) % 1000) / 100.0f;
      }
    }
  }
  Image img(kMaxTableImageSize);
  img.resize(encodeTable(t, img.data(), img.size()));
  return img;
}

constexpr uint8_t kAllButBc = 0xFFu & static_cast<uint8_t>(~(1u << 2));

}  // namespace

TEST_GROUP(TableChecker){};

// crc32Update resumes anywhere: every split point of a 1,496-octet buffer gives crc32.
TEST(TableChecker, IncrementalCrcEqualsWhole) {
  const Image img = makeImage(8, kAllButBc);
  const uint32_t whole = crc32(img.data(), img.size());
  for (size_t k = 0; k <= img.size(); ++k) {
    const uint32_t r = crc32Update(crc32Update(kCrc32Init, img.data(), k), img.data() + k, img.size() - k);
    UNSIGNED_LONGS_EQUAL(whole, crc32Final(r));
  }
  UNSIGNED_LONGS_EQUAL(kCrc32CheckValue,
                       crc32Final(crc32Update(kCrc32Init, reinterpret_cast<const uint8_t*>("123456789"), 9)));
}

// The step count of the largest image: 1 header + ceil(1492 / 64) = 24 CRC + 1 fields + 21 axes
// (+ 1 absent set zeroed with a decode target); each step checks at most kCrcSliceOctets of CRC or
// one axis. The whole-image CRC (trailer included) is the uplink's reference.
TEST(TableChecker, StepCountOfTheLargestImage) {
  const Image img = makeImage(8, kAllButBc);
  LONGS_EQUAL(kMaxValidTableImageSize, img.size());
  CoefficientTable standby;
  int steps = 0;
  STATUS_EQUAL(TableStatus::Ok, sliced(img, &standby, &steps));
  LONGS_EQUAL(1 + 24 + 1 + 21 + 1, steps);
  STATUS_EQUAL(TableStatus::Ok, sliced(img, nullptr, &steps));
  LONGS_EQUAL(1 + 24 + 1 + 21, steps);
  TableChecker c;
  c.start(img.data(), img.size(), nullptr);
  while (!c.step()) {
  }
  UNSIGNED_LONGS_EQUAL(crc32(img.data(), img.size()), c.imageCrc());
  LONGS_EQUAL(77, c.tableId());
  // The smallest image (no set): header, one CRC step, fields, 8 absent sets with a target.
  const Image small = makeImage(0, 0u);
  LONGS_EQUAL(68, small.size());
  STATUS_EQUAL(TableStatus::Ok, sliced(small, &standby, &steps));
  LONGS_EQUAL(1 + 1 + 1 + 8, steps);
  checkAgree(small, "smallest image");
}

// Every single-bit corruption of the largest valid image (11,968 flips): the reference, validateTable
// and the step-by-step checker (with and without a decode target) give the same status.
TEST(TableChecker, EverySingleBitFlipSameStatusAsReference) {
  const Image img = makeImage(8, kAllButBc);
  checkAgree(img, "the image itself");
  Image bad = img;
  long flips = 0;
  for (size_t bit = 0; bit < img.size() * 8; ++bit) {
    bad[bit / 8] = static_cast<uint8_t>(img[bit / 8] ^ (1u << (bit % 8)));
    char what[48];
    std::snprintf(what, sizeof what, "bit %zu", bit);
    checkAgree(bad, what);
    bad[bit / 8] = img[bit / 8];
    ++flips;
  }
  LONGS_EQUAL(11968L, flips);
}

// Corrupt fields under a good CRC (the checks after the CRC, and their order): every header octet
// set to several values, non-finite and out-of-range coefficients in every axis, and their
// combinations with a bad phase or coverage (NotFinite before BadPhaseParameters / BadCoverage
// before CoefficientRange, whatever the axis).
TEST(TableChecker, CorruptFieldsSameStatusAsReference) {
  const Image img = makeImage(8, kAllButBc);
  const uint8_t values[] = {0x00, 0x01, 0x02, 0x07, 0x08, 0x09, 0x40, 0x7F, 0x80, 0xFE, 0xFF};
  long cases = 0;
  for (size_t off = 0; off < kTableHeaderSize; ++off) {
    for (const uint8_t v : values) {
      Image bad = img;
      bad[off] = v;
      reseal(bad);
      char what[48];
      std::snprintf(what, sizeof what, "header octet %zu = 0x%02X", off, v);
      checkAgree(bad, what);
      ++cases;
    }
  }
  const uint32_t specials[] = {0x7F800000u, 0xFF800000u, 0x7FC00000u, 0x7F800001u, 0x4F000000u /*2^31*/,
                               0x45800000u /*4096*/, 0x45610000u /*3600*/, 0x45610001u};
  const size_t axis_octets = 4u * 17u;
  for (size_t a = 0; a < 21; ++a) {
    for (const uint32_t sp : specials) {
      for (size_t k : {size_t{0}, size_t{16}}) {
        Image bad = img;
        putU32(bad, kTableHeaderSize + a * axis_octets + 4u * k, sp);
        reseal(bad);
        checkAgree(bad, "one coefficient");
        Image cov = bad;  // with a bad coverage length (0) as well
        for (size_t i = 0; i < 8; ++i) cov[kOffCoverLength + i] = 0;
        reseal(cov);
        checkAgree(cov, "coefficient + coverage");
        Image ph = bad;  // with a bad phase parameter (AoL, t0 != 0)
        ph[kOffT0] = 0x3F;
        reseal(ph);
        checkAgree(ph, "coefficient + phase");
        cases += 3;
      }
    }
  }
  // A range failure early and a NaN late: NotFinite. A range failure and a NaN in the header: NotFinite.
  Image both = img;
  putU32(both, kTableHeaderSize, 0x4F000000u);
  putU32(both, kTableHeaderSize + 20 * axis_octets, 0x7FC00000u);
  reseal(both);
  STATUS_EQUAL(TableStatus::NotFinite, sliced(both, nullptr));
  checkAgree(both, "range then NaN");
  CHECK(cases > 1000);
}

// The resumable encoder writes what encodeTable writes, one header / axis / CRC slice per step.
TEST(TableChecker, EncoderStepsEqualEncodeTable) {
  for (int m : {0, 1, 8}) {
    for (uint8_t mask : {uint8_t{0}, uint8_t{0x01}, kAllButBc}) {
      const Image img = makeImage(m, mask);
      CoefficientTable t;
      CHECK(decodeTable(img.data(), img.size(), t) == TableStatus::Ok);
      Image out(kMaxValidTableImageSize, 0xEE);
      TableEncoder e;
      LONGS_EQUAL(img.size(), e.start(t, out.data(), out.size()));
      int steps = 1;
      while (!e.step()) ++steps;
      const int n_sets = setCount(mask);
      LONGS_EQUAL(1 + 3 * n_sets + static_cast<int>((img.size() - 4 + 63) / 64), steps);
      out.resize(img.size());
      CHECK(out == img);
    }
  }
  CoefficientTable t;
  std::memset(&t, 0, sizeof t);
  t.set_mask = kAllButBc;
  t.harmonics = 8;
  uint8_t small[100];
  TableEncoder e;
  LONGS_EQUAL(0, e.start(t, small, sizeof small));
  CHECK(e.done());
}

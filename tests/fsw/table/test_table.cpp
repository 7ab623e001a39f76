// Coefficient-table codec: fsw/table (table.hpp, crc32.hpp).
// Requirements: docs/design/table.md (TBL-001 ..). Format: docs/icd/coefficient-table.md.
// Host test code: the standard library and the heap are fine here.
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "table/crc32.hpp"
#include "table/table.hpp"

#include <CppUTest/TestHarness.h>

using namespace lfe;

namespace {

using Image = std::vector<uint8_t>;

#define STATUS_EQUAL(expected, actual) \
  STRCMP_EQUAL(tableStatusName(expected), tableStatusName(actual))

uint64_t bitsOf(double d) {
  uint64_t u = 0;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

uint32_t bitsOf(float f) {
  uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// Deterministic xorshift64 (no std::random: same sequence on every host).
struct Rng {
  uint64_t s;
  uint64_t next() {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return s;
  }
  // Uniform-ish in [-1, 1) with all 52 mantissa bits exercised.
  double unit() { return static_cast<double>(static_cast<int64_t>(next() >> 11) - (int64_t{1} << 52)) /
                         static_cast<double>(int64_t{1} << 52); }
};

CoefficientTable zeroTable() {
  CoefficientTable t;
  std::memset(&t, 0, sizeof t);
  return t;
}

// A valid ArgumentOfLatitude table with reference BC, coefficients of Wang et al.'s magnitudes
// (Wang et al.: datum conversions of 5..40"), decaying with the harmonic.
CoefficientTable makeTable(int harmonics, uint8_t mask, Pair reference, uint64_t seed) {
  CoefficientTable t = zeroTable();
  t.table_id = 0x1234;
  t.created_gps_s = 1400000000u;
  t.valid_from_gps_s = 1400086400u;
  t.valid_until_gps_s = 1402678400u;
  t.reference = reference;
  t.phase_source = PhaseSource::ArgumentOfLatitude;
  t.harmonics = static_cast<uint8_t>(harmonics);
  t.set_mask = mask;
  t.t0_gps_s = 0.0;
  t.omega0_rad_s = 0.0;
  t.ext_cover_start_rad = 1.0471975511965976;  // pi/3: a daylight arc
  t.ext_cover_length_rad = 3.141592653589793;
  Rng rng{seed * 0x9E3779B97F4A7C15ull + 1u};
  for (int s = 0; s < kSetCount; ++s) {
    if (((mask >> s) & 1) == 0) {
      continue;
    }
    for (int ax = 0; ax < kAxisCount; ++ax) {
      AxisCoefficients& c = t.sets[s].axis[ax];
      c.a0_arcsec = toCoefficient(25.0 * rng.unit());
      for (int n = 0; n < harmonics; ++n) {
        c.a_arcsec[n] = toCoefficient(15.0 * rng.unit() / (n + 1));
        c.b_arcsec[n] = toCoefficient(15.0 * rng.unit() / (n + 1));
      }
    }
  }
  return t;
}

Image encode(const CoefficientTable& t) {
  Image img(kMaxTableImageSize);
  const size_t n = encodeTable(t, img.data(), img.size());
  img.resize(n);
  return img;
}

TableStatus decode(const Image& img, CoefficientTable* out = nullptr) {
  CoefficientTable local;
  return decodeTable(img.data(), img.size(), out != nullptr ? *out : local);
}

void putU32(Image& img, size_t off, uint32_t v) {
  img[off] = static_cast<uint8_t>(v >> 24);
  img[off + 1] = static_cast<uint8_t>(v >> 16);
  img[off + 2] = static_cast<uint8_t>(v >> 8);
  img[off + 3] = static_cast<uint8_t>(v);
}

// Recompute the CRC trailer after a deliberate field change, so that the intended check fires.
void reseal(Image& img) {
  const size_t n = img.size() - kTableCrcSize;
  putU32(img, n, crc32(img.data(), n));
}

// Bit-exact comparison of every field and every coefficient slot (beyond M and absent too).
void checkTablesIdentical(const CoefficientTable& e, const CoefficientTable& a) {
  UNSIGNED_LONGS_EQUAL(e.table_id, a.table_id);
  UNSIGNED_LONGS_EQUAL(e.created_gps_s, a.created_gps_s);
  UNSIGNED_LONGS_EQUAL(e.valid_from_gps_s, a.valid_from_gps_s);
  UNSIGNED_LONGS_EQUAL(e.valid_until_gps_s, a.valid_until_gps_s);
  UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(e.reference), static_cast<unsigned>(a.reference));
  UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(e.phase_source), static_cast<unsigned>(a.phase_source));
  UNSIGNED_LONGS_EQUAL(e.harmonics, a.harmonics);
  UNSIGNED_LONGS_EQUAL(e.set_mask, a.set_mask);
  UNSIGNED_LONGLONGS_EQUAL(bitsOf(e.t0_gps_s), bitsOf(a.t0_gps_s));
  UNSIGNED_LONGLONGS_EQUAL(bitsOf(e.omega0_rad_s), bitsOf(a.omega0_rad_s));
  UNSIGNED_LONGLONGS_EQUAL(bitsOf(e.ext_cover_start_rad), bitsOf(a.ext_cover_start_rad));
  UNSIGNED_LONGLONGS_EQUAL(bitsOf(e.ext_cover_length_rad), bitsOf(a.ext_cover_length_rad));
  for (int s = 0; s < kSetCount; ++s) {
    for (int ax = 0; ax < kAxisCount; ++ax) {
      const AxisCoefficients& ce = e.sets[s].axis[ax];
      const AxisCoefficients& ca = a.sets[s].axis[ax];
      UNSIGNED_LONGLONGS_EQUAL(bitsOf(ce.a0_arcsec), bitsOf(ca.a0_arcsec));
      for (int n = 0; n < kMaxHarmonics; ++n) {
        UNSIGNED_LONGLONGS_EQUAL(bitsOf(ce.a_arcsec[n]), bitsOf(ca.a_arcsec[n]));
        UNSIGNED_LONGLONGS_EQUAL(bitsOf(ce.b_arcsec[n]), bitsOf(ca.b_arcsec[n]));
      }
    }
  }
}

// The source table as the decoder must return it: absent sets and harmonics beyond M zeroed.
CoefficientTable canonical(const CoefficientTable& t) {
  CoefficientTable c = t;
  for (int s = 0; s < kSetCount; ++s) {
    const bool here = ((t.set_mask >> s) & 1) != 0;
    for (int ax = 0; ax < kAxisCount; ++ax) {
      AxisCoefficients& a = c.sets[s].axis[ax];
      if (!here) {
        a.a0_arcsec = 0.0f;
      }
      for (int n = 0; n < kMaxHarmonics; ++n) {
        if (!here || n >= t.harmonics) {
          a.a_arcsec[n] = 0.0f;
          a.b_arcsec[n] = 0.0f;
        }
      }
    }
  }
  return c;
}

constexpr uint8_t bit(SetId s) { return setBit(s); }
constexpr uint8_t kAllButBc = 0xFFu & static_cast<uint8_t>(~(1u << 2));  // 7 sets: reference BC

}  // namespace

// ------------------------------------------------------------------------------------------------
TEST_GROUP(Crc32){};

// TBL-004. Expected values: the CRC RevEng catalogue entry CRC-32/ISO-HDLC (check 0xCBF43926) and
// zlib's crc32() ("a" -> 0xE8B7BE43, the quick brown fox -> 0x414FA339), computed independently
// with Python's zlib.crc32.
TEST(Crc32, CheckValueAndKnownVectors) {
  const char* check = "123456789";
  UNSIGNED_LONGS_EQUAL(kCrc32CheckValue, 0xCBF43926u);
  UNSIGNED_LONGS_EQUAL(0xCBF43926u, crc32(reinterpret_cast<const uint8_t*>(check), 9));
  UNSIGNED_LONGS_EQUAL(0xE8B7BE43u, crc32(reinterpret_cast<const uint8_t*>("a"), 1));
  const char* fox = "The quick brown fox jumps over the lazy dog";
  UNSIGNED_LONGS_EQUAL(0x414FA339u, crc32(reinterpret_cast<const uint8_t*>(fox), std::strlen(fox)));
  UNSIGNED_LONGS_EQUAL(0u, crc32(nullptr, 0));
  UNSIGNED_LONGS_EQUAL(0u, crc32(reinterpret_cast<const uint8_t*>(check), 0));
}

// TBL-004: the nibble-table implementation equals a bitwise reference on every byte value.
TEST(Crc32, MatchesBitwiseReference) {
  uint8_t data[256];
  for (int i = 0; i < 256; ++i) {
    data[i] = static_cast<uint8_t>(255 - i);
  }
  for (size_t len = 0; len <= sizeof data; ++len) {
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < len; ++i) {
      c ^= data[i];
      for (int k = 0; k < 8; ++k) {
        c = (c & 1u) != 0u ? (c >> 1) ^ 0xEDB88320u : c >> 1;
      }
    }
    UNSIGNED_LONGS_EQUAL(c ^ 0xFFFFFFFFu, crc32(data, len));
  }
}

// ------------------------------------------------------------------------------------------------
TEST_GROUP(TableFormat){};

// TBL-002: image size formula (docs/icd/coefficient-table.md, "Image size").
TEST(TableFormat, ImageSize) {
  UNSIGNED_LONGS_EQUAL(64u, kTableHeaderSize);
  UNSIGNED_LONGS_EQUAL(68u, tableImageSize(0, 0));
  UNSIGNED_LONGS_EQUAL(140u, tableImageSize(1, 2));         // ICD example 1
  UNSIGNED_LONGS_EQUAL(92u, tableImageSize(0, 2));          // ICD example 2
  UNSIGNED_LONGS_EQUAL(64u + 7u * 3u * 17u * 4u + 4u, tableImageSize(8, 7));
  UNSIGNED_LONGS_EQUAL(1496u, tableImageSize(8, 7));        // the largest valid image
  UNSIGNED_LONGS_EQUAL(1700u, kMaxTableImageSize);          // 64 + 8 * 3 * 17 * 4 + 4
  UNSIGNED_LONGS_EQUAL(kMaxTableImageSize, tableImageSize(kMaxHarmonics, kSetCount));
  UNSIGNED_LONGS_EQUAL(0u, tableImageSize(-1, 1));
  UNSIGNED_LONGS_EQUAL(0u, tableImageSize(kMaxHarmonics + 1, 1));
  UNSIGNED_LONGS_EQUAL(0u, tableImageSize(1, -1));
  UNSIGNED_LONGS_EQUAL(0u, tableImageSize(1, kSetCount + 1));
  LONGS_EQUAL(0, setCount(0));
  LONGS_EQUAL(8, setCount(0xFF));
  LONGS_EQUAL(7, setCount(kAllButBc));
  UNSIGNED_LONGS_EQUAL(0x80u, setBit(SetId::Ext));
  LONGS_EQUAL(static_cast<int>(SetId::BC), static_cast<int>(setOf(Pair::BC)));
}

// TBL-002, TBL-003: header fields land at the documented offsets, big-endian
// (offsets: docs/icd/coefficient-table.md, table "Header").
TEST(TableFormat, HeaderOffsetsBigEndian) {
  CoefficientTable t = makeTable(2, bit(SetId::AB) | bit(SetId::A), Pair::BC, 3);
  t.table_id = 0xA1B2;
  t.created_gps_s = 0x01020304u;
  t.valid_from_gps_s = 0x05060708u;
  t.valid_until_gps_s = 0x090A0B0Cu;
  t.ext_cover_start_rad = 1.0;   // 3F F0 00 00 00 00 00 00
  t.ext_cover_length_rad = 2.0;  // 40 00 00 00 00 00 00 00
  const Image img = encode(t);
  UNSIGNED_LONGS_EQUAL(188u, img.size());  // 64 + 2 sets x 3 axes x 5 values x 4 + 4 = 0xBC
  const uint8_t expected[64] = {
      'L', 'F', 'E', 'T', 0x00, 0x02, 0xA1, 0xB2, 0x00, 0x00, 0x00, 0xBC, 0x01, 0x02, 0x03, 0x04,
      0x05, 0x06, 0x07, 0x08, 0x09, 0x0A, 0x0B, 0x0C, 0x02, 0x01, 0x02, 0x09, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x3F, 0xF0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  MEMCMP_EQUAL(expected, img.data(), 64);
  // Body starts with set AB, yaw, a0 (big-endian IEEE-754 binary32 bits), then yaw a1.
  const uint32_t a0 = bitsOf(t.sets[0].axis[0].a0_arcsec);
  const uint32_t a1 = bitsOf(t.sets[0].axis[0].a_arcsec[0]);
  for (int i = 0; i < 4; ++i) {
    UNSIGNED_LONGS_EQUAL(static_cast<uint8_t>(a0 >> (24 - 8 * i)), img[64 + static_cast<size_t>(i)]);
    UNSIGNED_LONGS_EQUAL(static_cast<uint8_t>(a1 >> (24 - 8 * i)), img[68 + static_cast<size_t>(i)]);
  }
  // Trailer: CRC-32 of everything before it, big-endian.
  const uint32_t crc = crc32(img.data(), img.size() - 4);
  const size_t n = img.size();
  UNSIGNED_LONGS_EQUAL(crc, (uint32_t{img[n - 4]} << 24) | (uint32_t{img[n - 3]} << 16) |
                                (uint32_t{img[n - 2]} << 8) | uint32_t{img[n - 1]});
}

// TBL-012: stable snake_case status names (docs/icd/coefficient-table.md, "Validation").
TEST(TableFormat, StatusNames) {
  const char* names[] = {"ok", "too_short", "bad_magic", "bad_version", "length_mismatch", "bad_crc",
                         "bad_reference", "bad_phase_source", "bad_harmonic_count",
                         "bad_phase_parameters", "bad_window", "bad_coverage", "not_finite",
                         "coefficient_range", "bad_set_mask", "reserved_non_zero"};
  LONGS_EQUAL(static_cast<int>(TableStatus::kCount), static_cast<int>(sizeof names / sizeof names[0]));
  for (int i = 0; i < static_cast<int>(TableStatus::kCount); ++i) {
    STRCMP_EQUAL(names[i], tableStatusName(static_cast<TableStatus>(i)));
  }
  STRCMP_EQUAL("unknown", tableStatusName(TableStatus::kCount));
  STRCMP_EQUAL("unknown", tableStatusName(static_cast<TableStatus>(200)));
}

// TBL-010: encodeTable refuses M > max and a too-small buffer, and writes nothing past the image.
TEST(TableFormat, EncodeRefusals) {
  CoefficientTable t = makeTable(3, bit(SetId::AB) | bit(SetId::Ext), Pair::BC, 5);
  const size_t n = tableImageSize(3, 2);
  std::vector<uint8_t> buf(n + 16, 0xA5);
  UNSIGNED_LONGS_EQUAL(0u, encodeTable(t, buf.data(), n - 1));
  UNSIGNED_LONGS_EQUAL(0u, encodeTable(t, nullptr, n));
  UNSIGNED_LONGS_EQUAL(n, encodeTable(t, buf.data(), n));
  for (size_t i = n; i < buf.size(); ++i) {
    UNSIGNED_LONGS_EQUAL(0xA5u, buf[i]);
  }
  t.harmonics = kMaxHarmonics + 1;
  UNSIGNED_LONGS_EQUAL(0u, encodeTable(t, buf.data(), buf.size()));
}

// ------------------------------------------------------------------------------------------------
TEST_GROUP(TableRoundTrip){};

// TBL-001, TBL-009: encode -> decode -> encode is bit-exact for every M (0..8), every reference
// and every mask that leaves the reference set out (3 x 128 masks x 9 M). Expected values: the
// source table itself, with absent sets and harmonics beyond M zeroed (ICD "Body").
TEST(TableRoundTrip, AllHarmonicCountsMasksAndReferences) {
  for (int m = 0; m <= kMaxHarmonics; ++m) {
    for (int r = 0; r < 3; ++r) {
      const Pair ref = static_cast<Pair>(r);
      for (int mask = 0; mask < 256; ++mask) {
        if ((mask & setBit(setOf(ref))) != 0) {
          continue;
        }
        const CoefficientTable src =
            makeTable(m, static_cast<uint8_t>(mask), ref, static_cast<uint64_t>(m * 1000 + r * 300 + mask));
        const Image img = encode(src);
        UNSIGNED_LONGS_EQUAL(tableImageSize(m, setCount(static_cast<uint8_t>(mask))), img.size());
        CoefficientTable dec;
        std::memset(&dec, 0xFF, sizeof dec);  // garbage: the decoder must zero absent slots
        STATUS_EQUAL(TableStatus::Ok, decode(img, &dec));
        checkTablesIdentical(canonical(src), dec);
        const Image again = encode(dec);
        CHECK(img == again);
      }
    }
  }
}

// TBL-001: the Time phase source and special doubles (-0.0, subnormals, the range limits) survive
// the round trip bit for bit.
TEST(TableRoundTrip, TimeSourceAndSpecialValues) {
  CoefficientTable t = makeTable(2, bit(SetId::AC) | bit(SetId::C) | bit(SetId::Ext), Pair::AB, 9);
  t.phase_source = PhaseSource::Time;
  t.t0_gps_s = 1400000000.125;
  t.omega0_rad_s = kMaxOmega0RadS;  // upper limit is inclusive
  t.ext_cover_start_rad = -0.0;     // -0.0 >= 0 holds: accepted and kept as -0.0
  t.ext_cover_length_rad = 6.283185307179586;  // exactly the 2 pi literal: inclusive
  t.sets[1].axis[0].a0_arcsec = -0.0f;
  t.sets[1].axis[1].a_arcsec[0] = std::numeric_limits<float>::denorm_min();  // smallest subnormal
  t.sets[1].axis[2].b_arcsec[1] = -std::numeric_limits<float>::min();        // smallest normal
  t.sets[1].axis[2].a_arcsec[1] = std::nextafter(100.0f, 0.0f);              // full mantissa
  t.sets[5].axis[0].a0_arcsec = 3600.0f;  // the axis sum limit, inclusive
  t.sets[5].axis[0].a_arcsec[0] = 0.0f;
  t.sets[5].axis[0].b_arcsec[0] = 0.0f;
  t.sets[5].axis[0].a_arcsec[1] = 0.0f;
  t.sets[5].axis[0].b_arcsec[1] = 0.0f;
  t.table_id = 0;  // allowed (ICD "table_id"): TM tells "no table" by the kNoTable flag
  const Image img = encode(t);
  CoefficientTable dec;
  STATUS_EQUAL(TableStatus::Ok, decode(img, &dec));
  checkTablesIdentical(canonical(t), dec);
  CHECK(encode(dec) == img);
}

// TBL-010: entries beyond M and absent sets are not encoded, even if they hold garbage (NaN).
TEST(TableRoundTrip, EntriesBeyondMAndAbsentSetsIgnored) {
  const CoefficientTable clean = makeTable(2, bit(SetId::AB) | bit(SetId::Ext), Pair::BC, 11);
  CoefficientTable dirty = clean;
  for (int s = 0; s < kSetCount; ++s) {
    for (int ax = 0; ax < kAxisCount; ++ax) {
      for (int n = 2; n < kMaxHarmonics; ++n) {
        dirty.sets[s].axis[ax].a_arcsec[n] = std::nanf("");
        dirty.sets[s].axis[ax].b_arcsec[n] = std::numeric_limits<float>::infinity();
      }
    }
  }
  dirty.sets[static_cast<int>(SetId::A)].axis[1].a0_arcsec = std::nanf("");
  dirty.sets[static_cast<int>(SetId::BC)].axis[2].a0_arcsec = 1e9f;
  CHECK(encode(clean) == encode(dirty));
  STATUS_EQUAL(TableStatus::Ok, decode(encode(dirty)));
}

// ------------------------------------------------------------------------------------------------
TEST_GROUP(TableValidation) {
  CoefficientTable base;
  void setup() override {
    base = makeTable(1, bit(SetId::AB) | bit(SetId::A) | bit(SetId::Ext), Pair::BC, 21);
  }
  TableStatus statusOf(const CoefficientTable& t) { return decode(encode(t)); }
};

// TBL-005 (1): shorter than header + CRC.
TEST(TableValidation, TooShort) {
  CoefficientTable out;
  const Image img = encode(base);
  STATUS_EQUAL(TableStatus::TooShort, decodeTable(nullptr, img.size(), out));
  STATUS_EQUAL(TableStatus::TooShort, decodeTable(img.data(), 0, out));
  STATUS_EQUAL(TableStatus::TooShort, decodeTable(img.data(), 67, out));
  // 68 bytes passes this check (and fails later: LengthMismatch).
  STATUS_EQUAL(TableStatus::LengthMismatch, decodeTable(img.data(), 68, out));
}

// TBL-005 (2, 3): magic and version; CRC resealed so that only the intended check can fire.
TEST(TableValidation, MagicAndVersion) {
  for (size_t i = 0; i < 4; ++i) {
    Image img = encode(base);
    img[i] ^= 0x20;  // "lFET", ...
    reseal(img);
    STATUS_EQUAL(TableStatus::BadMagic, decode(img));
  }
  const uint8_t versions[][2] = {{0, 0}, {0, 1}, {0, 3}, {2, 0}, {0xFF, 0xFF}};
  for (const auto& v : versions) {
    Image img = encode(base);
    img[4] = v[0];
    img[5] = v[1];
    reseal(img);
    STATUS_EQUAL(TableStatus::BadVersion, decode(img));
  }
}

// TBL-005 (3): a format version 1 image (binary64 body) is refused as it stands, CRC intact:
// example 1 of the v1 ICD (git history of docs/icd/coefficient-table.md), 212 bytes.
TEST(TableValidation, Version1ImageRefused) {
  Image v1 = {0x4C, 0x46, 0x45, 0x54, 0x00, 0x01, 0x00, 0x2A, 0x00, 0x00, 0x00, 0xD4, 0x53, 0x72, 0x4E, 0x00,
              0x53, 0x73, 0x9F, 0x80, 0x53, 0x9B, 0x2C, 0x80, 0x02, 0x01, 0x01, 0x81, 0x00, 0x00, 0x00, 0x00};
  v1.resize(48, 0x00);  // t0, omega0: +0.0
  const uint8_t f64[][2] = {{0x3F, 0xF4}, {0x40, 0x08},                 // cover start 1.25, length 3
                            {0xC0, 0x04}, {0x40, 0x13}, {0xC0, 0x09},   // AB yaw -2.5 4.75 -3.125
                            {0x40, 0x14}, {0x40, 0x1A}, {0x40, 0x02},   // AB roll 5 6.5 2.25
                            {0x40, 0x04}, {0xC0, 0x10}, {0x40, 0x0C},   // AB pitch 2.5 -4 3.5
                            {0x40, 0x1E}, {0x40, 0x0A}, {0xC0, 0x12},   // Ext yaw 7.5 3.25 -4.5
                            {0xC0, 0x14}, {0x40, 0x23}, {0x40, 0x18},   // Ext roll -5 9.75 6
                            {0x40, 0x39}, {0xC0, 0x29}, {0x40, 0x20}};  // Ext pitch 25 -12.5 8.25
  for (const auto& d : f64) {
    v1.push_back(d[0]);
    v1.push_back(d[1]);
    v1.resize(v1.size() + 6, 0x00);
  }
  v1[48 + 15 * 8 + 2] = 0x80;  // 9.75 = 40 23 80 00 .., 8.25 = 40 20 80 00 ..
  v1[48 + 19 * 8 + 2] = 0x80;
  for (uint8_t b : {uint8_t{0xEF}, uint8_t{0x66}, uint8_t{0x44}, uint8_t{0xE5}}) v1.push_back(b);
  UNSIGNED_LONGS_EQUAL(212u, v1.size());
  UNSIGNED_LONGS_EQUAL(0xEF6644E5u, crc32(v1.data(), 208));  // the v1 ICD's CRC: bytes as listed
  STATUS_EQUAL(TableStatus::BadVersion, decode(v1));
  // Relabelled version 2 (CRC resealed), the v1 layout is no v2 image either: 212 octets is not
  // the v2 size of M = 1 with two sets (140).
  v1[5] = 2;
  reseal(v1);
  STATUS_EQUAL(TableStatus::LengthMismatch, decode(v1));
}

// TBL-016: toCoefficient rounds to the nearest binary32 once: for |x| <= 100" the absolute error
// is at most half a binary32 ulp in [64, 128), 2^-18" = 3.81e-6" (docs/design/table.md).
TEST(TableFormat, Binary32RoundingBound) {
  Rng rng{0xF10A7ull};
  double worst = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double x = 100.0 * rng.unit();
    const double err = std::fabs(static_cast<double>(toCoefficient(x)) - x);
    worst = err > worst ? err : worst;
    CHECK(err <= std::ldexp(1.0, -18));
    // nearest: neither neighbour of the rounded value is closer
    const float r = toCoefficient(x);
    CHECK(std::fabs(static_cast<double>(std::nextafter(r, 1e30f)) - x) >= err);
    CHECK(std::fabs(static_cast<double>(std::nextafter(r, -1e30f)) - x) >= err);
  }
  CHECK(worst > 3.7e-6);  // the bound is reached (values in [64, 100])
  CHECK(toCoefficient(0.1) == 0.1f);
  CHECK(toCoefficient(1e39) == std::numeric_limits<float>::infinity());
}

// TBL-005 (4, 6): length field vs bytes received, and vs what M and the mask imply.
TEST(TableValidation, LengthMismatch) {
  const Image good = encode(base);
  // (4) the field says one byte more / less than received.
  for (int delta : {-1, 1, 8, 1000}) {
    Image img = good;
    putU32(img, 8, static_cast<uint32_t>(static_cast<int>(img.size()) + delta));
    reseal(img);
    STATUS_EQUAL(TableStatus::LengthMismatch, decode(img));
  }
  {
    Image img = good;  // one byte appended: field (unchanged) differs from bytes received
    img.push_back(0);
    STATUS_EQUAL(TableStatus::LengthMismatch, decode(img));
  }
  // (6) length field consistent with the bytes, but M or the mask imply another size.
  {
    Image img = good;
    img[26] = 2;  // M 1 -> 2
    reseal(img);
    STATUS_EQUAL(TableStatus::LengthMismatch, decode(img));
  }
  {
    Image img = good;
    img[27] = static_cast<uint8_t>(img[27] | bit(SetId::C));  // one more set
    reseal(img);
    STATUS_EQUAL(TableStatus::LengthMismatch, decode(img));
  }
  {
    Image img = good;
    img[27] = static_cast<uint8_t>((img[27] & ~bit(SetId::A)) | bit(SetId::B));  // same count:
    reseal(img);                                              // the size agrees, decodes Ok
    STATUS_EQUAL(TableStatus::Ok, decode(img));
  }
}

// TBL-005 (5): M above the compile-time maximum (checked before the size it implies).
TEST(TableValidation, BadHarmonicCount) {
  for (uint8_t m : {uint8_t{9}, uint8_t{17}, uint8_t{255}}) {
    Image img = encode(base);
    img[26] = m;
    reseal(img);
    STATUS_EQUAL(TableStatus::BadHarmonicCount, decode(img));
  }
}

// TBL-004, TBL-005 (7): CRC mismatch, in the trailer and in the covered bytes.
TEST(TableValidation, BadCrc) {
  const Image good = encode(base);
  for (size_t i = good.size() - 4; i < good.size(); ++i) {
    Image img = good;
    img[i] ^= 0x10;
    STATUS_EQUAL(TableStatus::BadCrc, decode(img));
  }
  Image img = good;
  img[100] ^= 0x01;  // a coefficient bit
  STATUS_EQUAL(TableStatus::BadCrc, decode(img));
}

// TBL-005 (8): reserved header bytes 28..31.
TEST(TableValidation, ReservedNonZero) {
  for (size_t i = 28; i < 32; ++i) {
    Image img = encode(base);
    img[i] = 0x01;
    reseal(img);
    STATUS_EQUAL(TableStatus::ReservedNonZero, decode(img));
  }
}

// TBL-006 (9, 10): enumerations out of range.
TEST(TableValidation, BadReferenceAndPhaseSource) {
  for (uint8_t r : {uint8_t{3}, uint8_t{4}, uint8_t{255}}) {
    CoefficientTable t = base;
    t.reference = static_cast<Pair>(r);
    STATUS_EQUAL(TableStatus::BadReference, statusOf(t));
  }
  for (uint8_t p : {uint8_t{2}, uint8_t{255}}) {
    CoefficientTable t = base;
    t.phase_source = static_cast<PhaseSource>(p);
    STATUS_EQUAL(TableStatus::BadPhaseSource, statusOf(t));
  }
}

// TBL-006 (11): the reference pair's own set must not be present.
TEST(TableValidation, BadSetMask) {
  for (int r = 0; r < 3; ++r) {
    CoefficientTable t = makeTable(2, 0xFF, static_cast<Pair>(r), 31);
    STATUS_EQUAL(TableStatus::BadSetMask, statusOf(t));
    t.set_mask = static_cast<uint8_t>(0xFFu & ~static_cast<unsigned>(setBit(setOf(static_cast<Pair>(r)))));
    STATUS_EQUAL(TableStatus::Ok, statusOf(t));
  }
  CoefficientTable t = base;
  t.set_mask = 0;  // no set at all: valid (reference mode only, uncorrected externally)
  STATUS_EQUAL(TableStatus::Ok, statusOf(t));
}

// TBL-007 (12): validity window.
TEST(TableValidation, BadWindow) {
  CoefficientTable t = base;
  t.valid_until_gps_s = t.valid_from_gps_s;
  STATUS_EQUAL(TableStatus::BadWindow, statusOf(t));
  t.valid_until_gps_s = t.valid_from_gps_s - 1u;
  STATUS_EQUAL(TableStatus::BadWindow, statusOf(t));
  t.valid_until_gps_s = t.valid_from_gps_s + 1u;
  STATUS_EQUAL(TableStatus::Ok, statusOf(t));
}

// TBL-008 (13): NaN / infinity in any header f64 or any stored coefficient.
TEST(TableValidation, NotFinite) {
  const double bad[] = {std::nan(""), -std::nan(""), HUGE_VAL, -HUGE_VAL};
  for (double b : bad) {
    CoefficientTable t = base;
    t.t0_gps_s = b;
    STATUS_EQUAL(TableStatus::NotFinite, statusOf(t));
    t = base;
    t.omega0_rad_s = b;
    STATUS_EQUAL(TableStatus::NotFinite, statusOf(t));
    t = base;
    t.ext_cover_start_rad = b;
    STATUS_EQUAL(TableStatus::NotFinite, statusOf(t));
    t = base;
    t.ext_cover_length_rad = b;
    STATUS_EQUAL(TableStatus::NotFinite, statusOf(t));
    t = base;
    t.sets[0].axis[0].a0_arcsec = static_cast<float>(b);  // first body value
    STATUS_EQUAL(TableStatus::NotFinite, statusOf(t));
    t = base;
    t.sets[7].axis[2].b_arcsec[0] = static_cast<float>(b);  // last body value
    STATUS_EQUAL(TableStatus::NotFinite, statusOf(t));
  }
  // A binary32 NaN or infinity patched into the body directly (quiet, signalling, -infinity), and
  // the largest finite binary32, which passes this check (and fails the range check).
  for (uint32_t pattern : {0x7FC00000u, 0x7F800001u, 0xFF800000u, 0x7F7FFFFFu}) {
    Image img = encode(base);
    for (int i = 0; i < 4; ++i) {
      img[64 + 4 + static_cast<size_t>(i)] = static_cast<uint8_t>(pattern >> (24 - 8 * i));
    }
    reseal(img);
    STATUS_EQUAL(pattern == 0x7F7FFFFFu ? TableStatus::CoefficientRange : TableStatus::NotFinite, decode(img));
  }
}

// TBL-008 (14): phase parameters.
TEST(TableValidation, BadPhaseParameters) {
  CoefficientTable time = base;
  time.phase_source = PhaseSource::Time;
  time.t0_gps_s = 1400000000.0;
  time.omega0_rad_s = 0.0011;
  STATUS_EQUAL(TableStatus::Ok, statusOf(time));
  const double bad_omega[] = {0.0, -0.0, -0.0011, std::nextafter(kMaxOmega0RadS, 1.0), 1.0};
  for (double w : bad_omega) {
    CoefficientTable t = time;
    t.omega0_rad_s = w;
    STATUS_EQUAL(TableStatus::BadPhaseParameters, statusOf(t));
  }
  CoefficientTable t = time;
  t.omega0_rad_s = 4.9406564584124654e-324;  // tiny but > 0
  STATUS_EQUAL(TableStatus::Ok, statusOf(t));
  t = time;
  t.t0_gps_s = -1.0;
  STATUS_EQUAL(TableStatus::BadPhaseParameters, statusOf(t));
  t.t0_gps_s = 0.0;
  STATUS_EQUAL(TableStatus::Ok, statusOf(t));
  // Argument of latitude: t0 and omega0 exactly +0.0 (ICD: all eight bytes 00).
  const double nonzero[] = {1.0, 0.0011, -0.0, 4.9406564584124654e-324};
  for (double v : nonzero) {
    t = base;
    t.t0_gps_s = v;
    STATUS_EQUAL(TableStatus::BadPhaseParameters, statusOf(t));
    t = base;
    t.omega0_rad_s = v;
    STATUS_EQUAL(TableStatus::BadPhaseParameters, statusOf(t));
  }
}

// TBL-008 (15): external coverage interval; 2 pi is the literal 6.283185307179586.
TEST(TableValidation, BadCoverage) {
  const double two_pi = 6.283185307179586;
  const double bad_start[] = {-1e-12, -1.0, two_pi, 7.0};
  for (double s : bad_start) {
    CoefficientTable t = base;
    t.ext_cover_start_rad = s;
    STATUS_EQUAL(TableStatus::BadCoverage, statusOf(t));
  }
  const double bad_length[] = {0.0, -0.0, -1.0, std::nextafter(two_pi, 10.0), 10.0};
  for (double l : bad_length) {
    CoefficientTable t = base;
    t.ext_cover_length_rad = l;
    STATUS_EQUAL(TableStatus::BadCoverage, statusOf(t));
  }
  CoefficientTable t = base;
  t.ext_cover_start_rad = std::nextafter(two_pi, 0.0);
  t.ext_cover_length_rad = two_pi;
  STATUS_EQUAL(TableStatus::Ok, statusOf(t));  // wraps through 0: allowed
  t.ext_cover_start_rad = 0.0;
  t.ext_cover_length_rad = 4.9406564584124654e-324;
  STATUS_EQUAL(TableStatus::Ok, statusOf(t));
}

// TBL-008 (16): per-axis sum of |coefficients| against kMaxAxisSumArcsec = 3600".
TEST(TableValidation, CoefficientRange) {
  CoefficientTable t = base;
  AxisCoefficients& c = t.sets[7].axis[2];  // Ext pitch: the last axis in the image
  c.a0_arcsec = -1800.0f;
  c.a_arcsec[0] = 1000.0f;
  c.b_arcsec[0] = -800.0f;  // sum exactly 3600: allowed
  STATUS_EQUAL(TableStatus::Ok, statusOf(t));
  c.b_arcsec[0] = std::nextafter(-800.0f, -1000.0f);  // one binary32 ulp (6.1e-5") above
  STATUS_EQUAL(TableStatus::CoefficientRange, statusOf(t));
  t = base;
  t.sets[0].axis[1].a0_arcsec = -3600.5f;
  STATUS_EQUAL(TableStatus::CoefficientRange, statusOf(t));
  t = base;
  t.sets[3].axis[0].a_arcsec[0] = 3.0e38f;  // finite binary32, far out of range
  STATUS_EQUAL(TableStatus::CoefficientRange, statusOf(t));
  t = base;
  t.sets[3].axis[0].a_arcsec[0] = 3.0e38f;  // two of them: their sum exceeds binary32 but not the
  t.sets[3].axis[0].b_arcsec[0] = 3.0e38f;  // double in which it is formed
  STATUS_EQUAL(TableStatus::CoefficientRange, statusOf(t));
}

// TBL-005..TBL-008: the documented order. One image violates several checks at once; fixing
// them one by one exposes the next status in the ICD order.
TEST(TableValidation, DocumentedOrderAfterCrc) {
  CoefficientTable t = base;
  t.reference = static_cast<Pair>(3);
  t.phase_source = static_cast<PhaseSource>(2);
  t.valid_until_gps_s = t.valid_from_gps_s;
  t.sets[0].axis[0].a_arcsec[0] = std::nan("");
  t.omega0_rad_s = 0.5;
  t.ext_cover_length_rad = 0.0;
  t.sets[3].axis[1].a0_arcsec = 5000.0;
  Image img = encode(t);
  img[30] = 0x7F;
  reseal(img);
  STATUS_EQUAL(TableStatus::ReservedNonZero, decode(img));
  STATUS_EQUAL(TableStatus::BadReference, statusOf(t));
  t.reference = Pair::AB;  // AB's own set is present: BadSetMask is pending
  STATUS_EQUAL(TableStatus::BadPhaseSource, statusOf(t));
  t.phase_source = PhaseSource::ArgumentOfLatitude;
  STATUS_EQUAL(TableStatus::BadSetMask, statusOf(t));
  t.reference = Pair::BC;
  STATUS_EQUAL(TableStatus::BadWindow, statusOf(t));
  t.valid_until_gps_s = t.valid_from_gps_s + 86400u;
  STATUS_EQUAL(TableStatus::NotFinite, statusOf(t));
  t.sets[0].axis[0].a_arcsec[0] = 1.0;
  STATUS_EQUAL(TableStatus::BadPhaseParameters, statusOf(t));
  t.omega0_rad_s = 0.0;
  STATUS_EQUAL(TableStatus::BadCoverage, statusOf(t));
  t.ext_cover_length_rad = 1.0;
  STATUS_EQUAL(TableStatus::CoefficientRange, statusOf(t));
  t.sets[3].axis[1].a0_arcsec = 50.0;
  STATUS_EQUAL(TableStatus::Ok, statusOf(t));
}

// TBL-005: the order before the CRC (raw bytes, so no CRC is resealed on purpose).
TEST(TableValidation, DocumentedOrderBeforeCrc) {
  Image img = encode(base);
  img[0] = 'X';         // magic
  img[5] = 9;           // version
  img[11] ^= 0x01;      // length field
  img[26] = 12;         // M
  img[100] ^= 0x01;     // body (CRC)
  STATUS_EQUAL(TableStatus::BadMagic, decode(img));
  img[0] = 'L';
  STATUS_EQUAL(TableStatus::BadVersion, decode(img));
  img[5] = 2;
  STATUS_EQUAL(TableStatus::LengthMismatch, decode(img));
  img[11] ^= 0x01;
  STATUS_EQUAL(TableStatus::BadHarmonicCount, decode(img));
  img[26] = 0;
  STATUS_EQUAL(TableStatus::LengthMismatch, decode(img));
  img[26] = 1;
  STATUS_EQUAL(TableStatus::BadCrc, decode(img));
  img[100] ^= 0x01;
  STATUS_EQUAL(TableStatus::Ok, decode(img));
}

// ------------------------------------------------------------------------------------------------
TEST_GROUP(TableCorruption) {
  Image img;
  void setup() override {
    // Realistic maximal image: M = 8, reference BC, all 7 other sets (AB AC A B C ABC Ext).
    img = encode(makeTable(kMaxHarmonics, kAllButBc, Pair::BC, 77));
  }
};

// TBL-004, TBL-011: every single-byte corruption is rejected (xor 0x01, 0x80, 0xFF and one
// pseudo-random non-zero value per position). CRC-32 detects every burst of <= 32 bits, so the
// expected status is never Ok; most are BadCrc, header bytes may fail earlier checks.
TEST(TableCorruption, EverySingleByteRejected) {
  UNSIGNED_LONGS_EQUAL(1496u, img.size());
  STATUS_EQUAL(TableStatus::Ok, decode(img));
  Rng rng{0xC0FFEEull};
  int counts[static_cast<int>(TableStatus::kCount)] = {};
  Image bad = img;
  for (size_t i = 0; i < img.size(); ++i) {
    uint8_t r = 0;
    while (r == 0) {
      r = static_cast<uint8_t>(rng.next() >> 56);
    }
    for (uint8_t x : {uint8_t{0x01}, uint8_t{0x80}, uint8_t{0xFF}, r}) {
      bad[i] = static_cast<uint8_t>(img[i] ^ x);
      const TableStatus s = decode(bad);
      if (s == TableStatus::Ok) {
        char msg[64];
        std::snprintf(msg, sizeof msg, "byte %zu xor 0x%02X accepted", i, x);
        FAIL(msg);
      }
      ++counts[static_cast<int>(s)];
      bad[i] = img[i];
    }
  }
  CHECK(counts[static_cast<int>(TableStatus::BadCrc)] > 0);
  CHECK(counts[static_cast<int>(TableStatus::BadMagic)] == 16);
}

// TBL-004, TBL-011: every single-bit corruption of the largest valid image (1,496 octets, 11,968
// flips) is rejected, by the decoder, by the check-only validator and by the resumable checker run
// one step at a time as the uplink runs it (TableChecker, decoding into a standby); they agree.
// Expectation: CRC-32 detects every single-bit error at any length, and header bits may fail an
// earlier check first, so the status is never Ok.
TEST(TableCorruption, EverySingleBitRejected) {
  Image bad = img;
  long flips = 0;
  for (size_t bit = 0; bit < img.size() * 8; ++bit) {
    bad[bit / 8] = static_cast<uint8_t>(img[bit / 8] ^ (1u << (bit % 8)));
    const TableStatus s = decode(bad);
    if (s == TableStatus::Ok) {
      char msg[64];
      std::snprintf(msg, sizeof msg, "bit %zu flipped: accepted", bit);
      FAIL(msg);
    }
    STATUS_EQUAL(s, validateTable(bad.data(), bad.size(), nullptr));
    // The uplink's path: the resumable checker one step at a time, decoding into a standby.
    TableChecker checker;
    CoefficientTable standby;
    checker.start(bad.data(), bad.size(), &standby);
    int steps = 0;
    while (!checker.step() && steps < TableChecker::kMaxSteps) ++steps;
    STATUS_EQUAL(s, checker.status());
    bad[bit / 8] = img[bit / 8];
    ++flips;
  }
  LONGS_EQUAL(1496L * 8L, flips);
}

// TBL-011: truncation at every length, and the image followed by extra bytes, are rejected.
TEST(TableCorruption, TruncationAtEveryLength) {
  CoefficientTable out;
  for (size_t n = 0; n < img.size(); ++n) {
    const TableStatus s = decodeTable(img.data(), n, out);
    CHECK_TEXT(s == TableStatus::TooShort || s == TableStatus::LengthMismatch, tableStatusName(s));
  }
  Image longer = img;
  longer.push_back(0x00);
  STATUS_EQUAL(TableStatus::LengthMismatch, decode(longer));
}

// ------------------------------------------------------------------------------------------------
namespace {

struct HexBlock {
  std::string name;
  Image bytes;
};

// Every ```hex coefficient-table-... fenced block of the ICD, bytes as two-digit hex tokens.
std::vector<HexBlock> readIcdBlocks() {
  std::vector<HexBlock> blocks;
  std::ifstream in(std::string(LFE_SOURCE_DIR) + "/docs/icd/coefficient-table.md");
  if (!in) {
    return blocks;
  }
  const std::string fence = "```hex coefficient-table-";
  std::string line;
  HexBlock* cur = nullptr;
  while (std::getline(in, line)) {
    if (cur == nullptr) {
      if (line.compare(0, fence.size(), fence) == 0) {
        blocks.push_back(HexBlock{line.substr(7), {}});
        while (!blocks.back().name.empty() && std::isspace(static_cast<unsigned char>(blocks.back().name.back()))) {
          blocks.back().name.pop_back();
        }
        cur = &blocks.back();
      }
      continue;
    }
    if (line.compare(0, 3, "```") == 0) {
      cur = nullptr;
      continue;
    }
    std::istringstream tokens(line);
    std::string tok;
    while (tokens >> tok) {
      CHECK_TEXT(tok.size() == 2 && std::isxdigit(static_cast<unsigned char>(tok[0])) &&
                     std::isxdigit(static_cast<unsigned char>(tok[1])),
                 tok.c_str());
      cur->bytes.push_back(static_cast<uint8_t>(std::stoul(tok, nullptr, 16)));
    }
  }
  return blocks;
}

}  // namespace

TEST_GROUP(TableIcdExample){};

// TBL-013: the example dumps in docs/icd/coefficient-table.md decode Ok, re-encode bit for bit,
// and equal the decoded values listed next to them in that file (copied here by hand).
TEST(TableIcdExample, ExampleDumpsDecodeToListedValues) {
  const std::vector<HexBlock> blocks = readIcdBlocks();
  CHECK_TEXT(!blocks.empty(), "no ```hex coefficient-table-... block in docs/icd/coefficient-table.md");
  bool saw1 = false;
  bool saw2 = false;
  for (const HexBlock& b : blocks) {
    CoefficientTable dec;
    STATUS_EQUAL(TableStatus::Ok, decode(b.bytes, &dec));
    CHECK_TEXT(encode(dec) == b.bytes, b.name.c_str());
    if (b.name == "coefficient-table-example-1") {
      saw1 = true;
      // ICD "Example 1": M = 1, reference BC, argument of latitude, sets AB and Ext.
      CoefficientTable e = zeroTable();
      e.table_id = 42;
      e.created_gps_s = 1400000000u;
      e.valid_from_gps_s = 1400086400u;
      e.valid_until_gps_s = 1402678400u;
      e.reference = Pair::BC;
      e.phase_source = PhaseSource::ArgumentOfLatitude;
      e.harmonics = 1;
      e.set_mask = 0x81;
      e.ext_cover_start_rad = 1.25;
      e.ext_cover_length_rad = 3.0;
      const float ab[3][3] = {{-2.5f, 4.75f, -3.125f}, {5.0f, 6.5f, 2.25f}, {2.5f, -4.0f, 3.5f}};
      const float ex[3][3] = {{7.5f, 3.25f, -4.5f}, {-5.0f, 9.75f, 6.0f}, {25.0f, -12.5f, 8.25f}};
      for (int ax = 0; ax < 3; ++ax) {
        e.sets[0].axis[ax].a0_arcsec = ab[ax][0];
        e.sets[0].axis[ax].a_arcsec[0] = ab[ax][1];
        e.sets[0].axis[ax].b_arcsec[0] = ab[ax][2];
        e.sets[7].axis[ax].a0_arcsec = ex[ax][0];
        e.sets[7].axis[ax].a_arcsec[0] = ex[ax][1];
        e.sets[7].axis[ax].b_arcsec[0] = ex[ax][2];
      }
      UNSIGNED_LONGS_EQUAL(140u, b.bytes.size());
      UNSIGNED_LONGS_EQUAL(0x8438ABF8u, crc32(b.bytes.data(), 136));  // CRC listed in the ICD
      checkTablesIdentical(e, dec);
    } else if (b.name == "coefficient-table-example-2") {
      saw2 = true;
      // ICD "Example 2": M = 0, reference AB, time phase, sets AC and Ext.
      CoefficientTable e = zeroTable();
      e.table_id = 7;
      e.created_gps_s = 1400000000u;
      e.valid_from_gps_s = 1400000000u;
      e.valid_until_gps_s = 1400604800u;
      e.reference = Pair::AB;
      e.phase_source = PhaseSource::Time;
      e.harmonics = 0;
      e.set_mask = 0x82;
      e.t0_gps_s = 1400000000.0;
      e.omega0_rad_s = 0.0011093;
      e.ext_cover_start_rad = 0.0;
      e.ext_cover_length_rad = 6.283185307179586;
      const float ac[3] = {-3.5f, 8.0f, 1.5f};
      const float ex[3] = {7.5f, -5.0f, 25.0f};
      for (int ax = 0; ax < 3; ++ax) {
        e.sets[1].axis[ax].a0_arcsec = ac[ax];
        e.sets[7].axis[ax].a0_arcsec = ex[ax];
      }
      UNSIGNED_LONGS_EQUAL(92u, b.bytes.size());
      UNSIGNED_LONGS_EQUAL(0x520450F2u, crc32(b.bytes.data(), 88));
      checkTablesIdentical(e, dec);
    }
  }
  CHECK_TEXT(saw1, "coefficient-table-example-1 missing from the ICD");
  CHECK_TEXT(saw2, "coefficient-table-example-2 missing from the ICD");
}

// Packet codec (hal/codec/packets.hpp): round trips, byte layouts, and every decoder check in
// its documented order (docs/icd/README.md "Decoder check order").
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <string>

// CppUTest after the standard headers: its leak detector redefines new.
#include <CppUTest/TestHarness.h>

#include "codec/packets.hpp"
#include "codec/space_packet.hpp"
#include "codec_test_util.hpp"

using namespace lfe;
using namespace lfe::hal;
using namespace codec_test;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool isHeaderOrCrcReason(Reject r) {
  return r == Reject::BadHeader || r == Reject::WrongApid || r == Reject::LengthMismatch ||
         r == Reject::BadCrc;
}

void checkQuatBits(const WireQuat& a, const WireQuat& b) {
  CHECK_TRUE(sameBits(a.w, b.w));
  CHECK_TRUE(sameBits(a.x, b.x));
  CHECK_TRUE(sameBits(a.y, b.y));
  CHECK_TRUE(sameBits(a.z, b.z));
}

// Encodes kind k's sample into b (sized 256) and returns its size.
size_t encodeKind(const Kind& k, uint8_t* b) {
  std::memset(b, 0, 256);
  const size_t n = k.encodeSample(b, 256);
  UNSIGNED_LONGS_EQUAL(k.size, n);
  return n;
}

// Sets header bits (octets 0-5) and reseals: only the header is wrong.
Reject decodeWithHeader(const Kind& k, uint16_t word0, uint16_t word1, uint16_t length) {
  uint8_t b[256];
  const size_t n = encodeKind(k, b);
  putU16(b + 0, word0);
  putU16(b + 2, word1);
  putU16(b + 4, length);
  resealCrc(b, n);
  return k.decode(b, n);
}

// Sets the f64 at offset to v, reseals, decodes.
Reject decodeWithF64(const Kind& k, size_t offset, double v) {
  uint8_t b[256];
  const size_t n = encodeKind(k, b);
  putF64(b + offset, v);
  resealCrc(b, n);
  return k.decode(b, n);
}

// ORs mask into octet offset, reseals, decodes.
Reject decodeWithOr(const Kind& k, size_t offset, uint8_t mask) {
  uint8_t b[256];
  const size_t n = encodeKind(k, b);
  b[offset] = static_cast<uint8_t>(b[offset] | mask);
  resealCrc(b, n);
  return k.decode(b, n);
}

Reject decodeStarWithQuat(const WireQuat& q) {
  StarSample s = sampleStar();
  s.q_j2000_from_sensor = q;
  uint8_t b[kStarSampleBytes];
  UNSIGNED_LONGS_EQUAL(kStarSampleBytes, encodeStarSample(s, b, sizeof b));
  StarSample out{};
  return decodeStarSample(b, sizeof b, out);
}

Reject decodeGpsWith(const double (&r)[3], const double (&v)[3]) {
  GpsFix g = sampleGps();
  for (int i = 0; i < 3; ++i) {
    g.r_ecef_m[i] = r[i];
    g.v_ecef_m_s[i] = v[i];
  }
  uint8_t b[kGpsFixBytes];
  UNSIGNED_LONGS_EQUAL(kGpsFixBytes, encodeGpsFix(g, b, sizeof b));
  GpsFix out{};
  return decodeGpsFix(b, sizeof b, out);
}
}  // namespace

TEST_GROUP(Packets){};

// ---------------------------------------------------------------- layout constants

TEST(Packets, SizesOffsetsAndApids) {
  UNSIGNED_LONGS_EQUAL(51u, kStarSampleBytes);
  UNSIGNED_LONGS_EQUAL(67u, kGpsFixBytes);
  UNSIGNED_LONGS_EQUAL(61u, kAttitudeTmBytes);
  UNSIGNED_LONGS_EQUAL(169u, kDiagnosticsTmBytes);
  UNSIGNED_LONGS_EQUAL(0x101u, kApidStarA);
  UNSIGNED_LONGS_EQUAL(0x102u, kApidStarB);
  UNSIGNED_LONGS_EQUAL(0x103u, kApidStarC);
  UNSIGNED_LONGS_EQUAL(0x110u, kApidGps);
  UNSIGNED_LONGS_EQUAL(0x120u, kApidAttitudeTm);
  UNSIGNED_LONGS_EQUAL(0x121u, kApidDiagnosticsTm);
  UNSIGNED_LONGS_EQUAL(0x103u, apidOfHead(Head::C));
  // Each layout is contiguous: last field + its size = CRC offset = size - 2.
  UNSIGNED_LONGS_EQUAL(kStarSampleBytes - 2, star_offset::kSpare + 1);
  UNSIGNED_LONGS_EQUAL(kStarSampleBytes - 2, star_offset::kCrc);
  UNSIGNED_LONGS_EQUAL(kGpsFixBytes - 2, gps_offset::kSpare + 2);
  UNSIGNED_LONGS_EQUAL(kAttitudeTmBytes - 2, attitude_tm_offset::kPhase + 8);
  UNSIGNED_LONGS_EQUAL(kDiagnosticsTmBytes - 2, diagnostics_tm_offset::kRejected + 16 * 4);
  UNSIGNED_LONGS_EQUAL(diagnostics_tm_offset::kAccepted, diagnostics_tm_offset::kIbaDeviation + 9 * 8);
}

// ---------------------------------------------------------------- byte-level expectation

// Written by hand from the ICD (docs/icd/star-sensor-packet.md), not from the encoder.
TEST(Packets, StarSampleBytesByHand) {
  StarSample s = sampleStar();
  s.q_j2000_from_sensor = WireQuat{0.5, -0.5, 1.0, -2.0};  // (not unit: the encoder does not care)
  uint8_t b[kStarSampleBytes];
  UNSIGNED_LONGS_EQUAL(51u, encodeStarSample(s, b, sizeof b));
  const uint8_t expected[49] = {
      0x09, 0x01, 0xD0, 0x92, 0x00, 0x2C,              // TM, sec hdr, APID 0x101, 11|4242, 44
      0x53, 0x72, 0x4E, 0x00, 0x40, 0x00, 0x00,        // CUC 1400000000 s + 0x400000 / 2^24 s
      0x3F, 0xE0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // q_w  0.5
      0xBF, 0xE0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // q_x -0.5
      0x3F, 0xF0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // q_y  1.0
      0xC0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // q_z -2.0
      0x00, 0x11,                                      // status: attitude valid | tracking
      0x0C,                                            // 12 stars
      0x00};                                           // spare
  MEMCMP_EQUAL(expected, b, sizeof expected);
  UNSIGNED_LONGS_EQUAL(crc16Ccitt(expected, sizeof expected), getU16(b + 49));
}

// ---------------------------------------------------------------- round trips, bit for bit

TEST(Packets, StarSampleRoundTrip) {
  const Head heads[3] = {Head::A, Head::B, Head::C};
  for (int i = 0; i < 3; ++i) {
    StarSample s{heads[i], static_cast<uint16_t>(16383 - i), 1400000000.123456789 + i,
                 {-0.0, 0.6, -0.8, 0.0}, static_cast<uint16_t>(0x001F - i), static_cast<uint8_t>(255 - i)};
    uint8_t b[kStarSampleBytes];
    UNSIGNED_LONGS_EQUAL(51u, encodeStarSample(s, b, sizeof b));
    UNSIGNED_LONGS_EQUAL(0x101u + static_cast<unsigned>(i), getU16(b) & 0x7FFu);
    StarSample d{};
    CHECK_REJECT(Reject::None, decodeStarSample(b, sizeof b, d));
    CHECK_TRUE(d.head == s.head);
    UNSIGNED_LONGS_EQUAL(s.seq_count, d.seq_count);
    CHECK_TRUE(sameBits(s.t_s, d.t_s));
    checkQuatBits(s.q_j2000_from_sensor, d.q_j2000_from_sensor);
    UNSIGNED_LONGS_EQUAL(s.status, d.status);
    UNSIGNED_LONGS_EQUAL(s.stars_tracked, d.stars_tracked);
    uint8_t again[kStarSampleBytes];
    UNSIGNED_LONGS_EQUAL(51u, encodeStarSample(d, again, sizeof again));
    MEMCMP_EQUAL(b, again, sizeof b);
  }
}

TEST(Packets, GpsFixRoundTrip) {
  const GpsFix g{16383, 1400000001.000000119, {-2213829.887, 5215456.376, 3869830.997},
                 {-188.197, 4552.314, -6204.102}, 0x00, 255};
  uint8_t b[kGpsFixBytes];
  UNSIGNED_LONGS_EQUAL(67u, encodeGpsFix(g, b, sizeof b));
  GpsFix d{};
  CHECK_REJECT(Reject::None, decodeGpsFix(b, sizeof b, d));
  UNSIGNED_LONGS_EQUAL(g.seq_count, d.seq_count);
  CHECK_TRUE(sameBits(g.t_s, d.t_s));
  for (int i = 0; i < 3; ++i) {
    CHECK_TRUE(sameBits(g.r_ecef_m[i], d.r_ecef_m[i]));
    CHECK_TRUE(sameBits(g.v_ecef_m_s[i], d.v_ecef_m_s[i]));
  }
  UNSIGNED_LONGS_EQUAL(g.status, d.status);
  UNSIGNED_LONGS_EQUAL(g.sats_used, d.sats_used);
  uint8_t again[kGpsFixBytes];
  encodeGpsFix(d, again, sizeof again);
  MEMCMP_EQUAL(b, again, sizeof b);
}

TEST(Packets, AttitudeTmRoundTrip) {
  const AttitudeTm a{12345, 1400000000.1, {0.1, -0.2, 0.3, std::sqrt(1.0 - 0.14)}, 6, 0x1FFF, 65535,
                     6.283185307179586};
  uint8_t b[kAttitudeTmBytes];
  UNSIGNED_LONGS_EQUAL(61u, encodeAttitudeTm(a, b, sizeof b));
  AttitudeTm d{};
  CHECK_REJECT(Reject::None, decodeAttitudeTm(b, sizeof b, d));
  UNSIGNED_LONGS_EQUAL(a.seq_count, d.seq_count);
  CHECK_TRUE(sameBits(a.t_s, d.t_s));
  checkQuatBits(a.q_j2000_from_cam, d.q_j2000_from_cam);
  UNSIGNED_LONGS_EQUAL(a.mode, d.mode);
  UNSIGNED_LONGS_EQUAL(a.flags, d.flags);
  UNSIGNED_LONGS_EQUAL(a.table_id, d.table_id);
  CHECK_TRUE(sameBits(a.phase_rad, d.phase_rad));
  uint8_t again[kAttitudeTmBytes];
  encodeAttitudeTm(d, again, sizeof again);
  MEMCMP_EQUAL(b, again, sizeof b);
}

TEST(Packets, DiagnosticsTmRoundTrip) {
  DiagnosticsTm t{};
  t.seq_count = 777;
  t.t_s = 1400000000.9;
  t.mode = 5;
  t.iba_valid_mask = 2;
  for (int i = 0; i < 3; ++i) {
    t.iba_deviation_rad[i] = 1e-5 * (i + 1);
    t.internal_correction_rad[i] = -2e-5 * (i + 1);
    t.external_correction_rad[i] = 3e-5 * (i + 1) + 1e-300;  // low bits matter
  }
  for (int i = 0; i < 4; ++i) t.accepted[i] = 0xFFFFFFF0u + static_cast<uint32_t>(i);
  for (int i = 1; i < kRejectCount; ++i) t.rejected[i] = 1000u * static_cast<uint32_t>(i) + 7u;
  uint8_t b[kDiagnosticsTmBytes];
  UNSIGNED_LONGS_EQUAL(169u, encodeDiagnosticsTm(t, b, sizeof b));
  DiagnosticsTm d{};
  CHECK_REJECT(Reject::None, decodeDiagnosticsTm(b, sizeof b, d));
  UNSIGNED_LONGS_EQUAL(t.seq_count, d.seq_count);
  CHECK_TRUE(sameBits(t.t_s, d.t_s));
  UNSIGNED_LONGS_EQUAL(t.mode, d.mode);
  UNSIGNED_LONGS_EQUAL(t.iba_valid_mask, d.iba_valid_mask);
  for (int i = 0; i < 3; ++i) {
    CHECK_TRUE(sameBits(t.iba_deviation_rad[i], d.iba_deviation_rad[i]));
    CHECK_TRUE(sameBits(t.internal_correction_rad[i], d.internal_correction_rad[i]));
    CHECK_TRUE(sameBits(t.external_correction_rad[i], d.external_correction_rad[i]));
  }
  for (int i = 0; i < 4; ++i) UNSIGNED_LONGS_EQUAL(t.accepted[i], d.accepted[i]);
  for (int i = 0; i < 16; ++i) UNSIGNED_LONGS_EQUAL(t.rejected[i], d.rejected[i]);
  uint8_t again[kDiagnosticsTmBytes];
  encodeDiagnosticsTm(d, again, sizeof again);
  MEMCMP_EQUAL(b, again, sizeof b);
}

// ---------------------------------------------------------------- steps 1 and 5: length

TEST(Packets, EveryShorterLengthIsTruncated) {
  for (int k = 0; k < kKindCount; ++k) {
    const Kind& kind = kinds()[k];
    uint8_t b[256];
    const size_t n = encodeKind(kind, b);
    CHECK_REJECT(Reject::None, kind.decode(b, n));
    for (size_t len = 0; len < n; ++len) {
      CHECK_REJECT_TEXT(Reject::Truncated, kind.decode(b, len), what(kind, "len", len));
    }
    CHECK_REJECT(Reject::Truncated, kind.decode(nullptr, 0));
    CHECK_REJECT(Reject::Truncated, kind.decode(nullptr, n));
  }
}

TEST(Packets, LongerBufferIsLengthMismatch) {
  for (int k = 0; k < kKindCount; ++k) {
    const Kind& kind = kinds()[k];
    uint8_t b[256];
    const size_t n = encodeKind(kind, b);
    CHECK_REJECT_TEXT(Reject::LengthMismatch, kind.decode(b, n + 1), what(kind, "n+1"));
    CHECK_REJECT_TEXT(Reject::LengthMismatch, kind.decode(b, 256), what(kind, "256"));
  }
}

// ---------------------------------------------------------------- step 2: header

TEST(Packets, BadHeaderFields) {
  for (int k = 0; k < kKindCount; ++k) {
    const Kind& kind = kinds()[k];
    const uint16_t word0 = static_cast<uint16_t>(0x0800u | kind.apid);
    const uint16_t word1 = 0xC000u | 5u;
    const uint16_t length = static_cast<uint16_t>(kind.size - 7);
    CHECK_REJECT(Reject::None, decodeWithHeader(kind, word0, word1, length));
    for (uint16_t version = 1; version < 8; ++version) {
      CHECK_REJECT_TEXT(Reject::BadHeader,
                        decodeWithHeader(kind, static_cast<uint16_t>(word0 | (version << 13)), word1, length),
                        what(kind, "version", version));
    }
    CHECK_REJECT(Reject::BadHeader, decodeWithHeader(kind, word0 | 0x1000u, word1, length));  // TC
    CHECK_REJECT(Reject::BadHeader, decodeWithHeader(kind, word0 & 0xF7FFu, word1, length));  // no sec hdr
    for (uint16_t flags = 0; flags < 3; ++flags) {
      CHECK_REJECT_TEXT(Reject::BadHeader,
                        decodeWithHeader(kind, word0, static_cast<uint16_t>((flags << 14) | 5u), length),
                        what(kind, "seq flags", flags));
    }
    // Header is checked before the APID and the length.
    CHECK_REJECT(Reject::BadHeader, decodeWithHeader(kind, 0x1FFFu, 0x0000u, 0u));
  }
}

// ---------------------------------------------------------------- step 3: APID

TEST(Packets, WrongApid) {
  for (int k = 0; k < kKindCount; ++k) {
    const Kind& kind = kinds()[k];
    const uint16_t word1 = 0xC000u;
    const uint16_t length = static_cast<uint16_t>(kind.size - 7);
    const uint16_t others[] = {0x000, 0x100, 0x104, 0x111, 0x122, 0x7FF,
                               static_cast<uint16_t>(kind.apid ^ 0x400u)};
    for (uint16_t apid : others) {
      CHECK_REJECT_TEXT(Reject::WrongApid,
                        decodeWithHeader(kind, static_cast<uint16_t>(0x0800u | apid), word1, length),
                        what(kind, "apid", apid));
    }
    // APID is checked before the length: another packet type is WrongApid, not LengthMismatch.
    for (int j = 0; j < kKindCount; ++j) {
      if (j == k) continue;
      uint8_t b[256];
      const size_t n = encodeKind(kinds()[j], b);
      CHECK_REJECT_TEXT(Reject::WrongApid, kind.decode(b, n), what(kind, "packet of kind", static_cast<size_t>(j)));
    }
  }
  // The star decoder reads all three heads and only them.
  const Kind& star = kinds()[0];
  for (uint16_t apid = 0x101; apid <= 0x103; ++apid) {
    CHECK_REJECT(Reject::None, decodeWithHeader(star, static_cast<uint16_t>(0x0800u | apid), 0xC000u, 44u));
  }
}

TEST(Packets, StarHeadComesFromApid) {
  uint8_t b[kStarSampleBytes];
  encodeStarSample(sampleStar(), b, sizeof b);
  const Head heads[3] = {Head::A, Head::B, Head::C};
  for (int i = 0; i < 3; ++i) {
    putU16(b, static_cast<uint16_t>(0x0800u | (0x101u + static_cast<unsigned>(i))));
    resealCrc(b, sizeof b);
    StarSample s{};
    CHECK_REJECT(Reject::None, decodeStarSample(b, sizeof b, s));
    CHECK_TRUE(s.head == heads[i]);
  }
}

// ---------------------------------------------------------------- step 4: length field

TEST(Packets, LengthFieldMismatch) {
  for (int k = 0; k < kKindCount; ++k) {
    const Kind& kind = kinds()[k];
    const uint16_t word0 = static_cast<uint16_t>(0x0800u | kind.apid);
    const uint16_t length = static_cast<uint16_t>(kind.size - 7);
    const uint16_t wrong[] = {0, static_cast<uint16_t>(length - 1), static_cast<uint16_t>(length + 1),
                              0xFFFF};
    for (uint16_t l : wrong) {
      CHECK_REJECT_TEXT(Reject::LengthMismatch, decodeWithHeader(kind, word0, 0xC000u, l),
                        what(kind, "length field", l));
    }
    // The length field is checked before the buffer size: a consistent longer packet is still
    // a length mismatch, and so is a short buffer with a wrong length field.
    uint8_t b[256];
    const size_t n = encodeKind(kind, b);
    putU16(b + 4, static_cast<uint16_t>(length + 1));
    resealCrc(b, n + 1);
    CHECK_REJECT(Reject::LengthMismatch, kind.decode(b, n + 1));
    CHECK_REJECT(Reject::LengthMismatch, kind.decode(b, 6));
  }
}

// ---------------------------------------------------------------- step 6: CRC

TEST(Packets, BadCrc) {
  for (int k = 0; k < kKindCount; ++k) {
    const Kind& kind = kinds()[k];
    uint8_t b[256];
    const size_t n = encodeKind(kind, b);
    const uint16_t good = getU16(b + n - 2);
    putU16(b + n - 2, static_cast<uint16_t>(good ^ 0x0001u));
    CHECK_REJECT(Reject::BadCrc, kind.decode(b, n));
    putU16(b + n - 2, 0u);
    CHECK_REJECT(Reject::BadCrc, kind.decode(b, n));
    putU16(b + n - 2, good);
    // Reserved/NaN errors are not looked at before the CRC.
    b[n - 3] = static_cast<uint8_t>(b[n - 3] ^ 0xFFu);
    CHECK_REJECT(Reject::BadCrc, kind.decode(b, n));
  }
}

// Every single-bit error of every octet is detected: in the header by a header check or the
// CRC, elsewhere by the CRC.
TEST(Packets, EverySingleBitFlipIsRejected) {
  for (int k = 0; k < kKindCount; ++k) {
    const Kind& kind = kinds()[k];
    uint8_t b[256];
    const size_t n = encodeKind(kind, b);
    for (size_t octet = 0; octet < n; ++octet) {
      for (int bit = 0; bit < 8; ++bit) {
        b[octet] = static_cast<uint8_t>(b[octet] ^ (1u << bit));
        const Reject r = kind.decode(b, n);
        b[octet] = static_cast<uint8_t>(b[octet] ^ (1u << bit));
        if (octet >= 6) {
          CHECK_REJECT_TEXT(Reject::BadCrc, r, what(kind, "flip octet/bit", octet, static_cast<size_t>(bit)));
        } else if (!isHeaderOrCrcReason(r)) {
          FAIL(what(kind, "header flip not rejected by header/CRC check", octet, static_cast<size_t>(bit)).c_str());
        }
      }
    }
    CHECK_REJECT(Reject::None, kind.decode(b, n));
  }
}

// ---------------------------------------------------------------- step 7: reserved bits

TEST(Packets, StarReservedBits) {
  const Kind& star = kinds()[0];
  for (int bit = 5; bit < 16; ++bit) {  // status u16 at 45: bits 5-15 reserved
    const size_t octet = bit < 8 ? 46u : 45u;
    CHECK_REJECT_TEXT(Reject::ReservedBits,
                      decodeWithOr(star, octet, static_cast<uint8_t>(1u << (bit % 8))),
                      what(star, "status bit", static_cast<size_t>(bit)));
  }
  for (int bit = 0; bit < 8; ++bit) {
    CHECK_REJECT(Reject::ReservedBits, decodeWithOr(star, 48, static_cast<uint8_t>(1u << bit)));
  }
  CHECK_REJECT(Reject::None, decodeWithOr(star, 46, 0x1F));  // all defined bits
}

TEST(Packets, GpsReservedBits) {
  const Kind& gps = kinds()[1];
  for (int bit = 1; bit < 8; ++bit) {
    CHECK_REJECT(Reject::ReservedBits, decodeWithOr(gps, 61, static_cast<uint8_t>(1u << bit)));
  }
  for (int bit = 0; bit < 8; ++bit) {
    CHECK_REJECT(Reject::ReservedBits, decodeWithOr(gps, 63, static_cast<uint8_t>(1u << bit)));
    CHECK_REJECT(Reject::ReservedBits, decodeWithOr(gps, 64, static_cast<uint8_t>(1u << bit)));
  }
  CHECK_REJECT(Reject::None, decodeWithOr(gps, 61, 0x01));
}

TEST(Packets, AttitudeTmReservedBits) {
  const Kind& att = kinds()[2];
  for (int bit = 3; bit < 8; ++bit) {  // mode at 45: bits 3-7
    CHECK_REJECT(Reject::ReservedBits, decodeWithOr(att, 45, static_cast<uint8_t>(1u << bit)));
  }
  for (int bit = 0; bit < 8; ++bit) {  // spare at 46
    CHECK_REJECT(Reject::ReservedBits, decodeWithOr(att, 46, static_cast<uint8_t>(1u << bit)));
  }
  for (int bit = 5; bit < 8; ++bit) {  // flags u16 at 47: bits 13-15 in octet 47
    CHECK_REJECT(Reject::ReservedBits, decodeWithOr(att, 47, static_cast<uint8_t>(1u << bit)));
  }
  CHECK_REJECT(Reject::None, decodeWithOr(att, 47, 0x1F));
  CHECK_REJECT(Reject::None, decodeWithOr(att, 48, 0xFF));
  CHECK_REJECT(Reject::None, decodeWithOr(att, 49, 0xFF));  // table id: any value
}

TEST(Packets, DiagnosticsTmReservedBits) {
  const Kind& diag = kinds()[3];
  for (int bit = 3; bit < 8; ++bit) {
    CHECK_REJECT(Reject::ReservedBits, decodeWithOr(diag, 13, static_cast<uint8_t>(1u << bit)));
    CHECK_REJECT(Reject::ReservedBits, decodeWithOr(diag, 14, static_cast<uint8_t>(1u << bit)));
  }
  // rejected[0] (Reject::None) and rejected[13..15] (codes not defined yet) must be 0.
  const size_t reserved_slots[] = {0, 13, 14, 15};
  for (size_t slot : reserved_slots) {
    CHECK_REJECT_TEXT(Reject::ReservedBits, decodeWithOr(diag, 103 + 4 * slot + 3, 0x01),
                      what(diag, "rejected slot", slot));
    CHECK_REJECT_TEXT(Reject::ReservedBits, decodeWithOr(diag, 103 + 4 * slot, 0x80),
                      what(diag, "rejected slot", slot));
  }
  for (size_t slot = 1; slot < 13; ++slot) {
    CHECK_REJECT(Reject::None, decodeWithOr(diag, 103 + 4 * slot, 0x80));
  }
}

// ---------------------------------------------------------------- step 8: finite

TEST(Packets, EveryF64FieldMustBeFinite) {
  uint64_t nan_payload_bits = 0x7FF0000000000001ull;  // signalling NaN
  double snan = 0.0;
  std::memcpy(&snan, &nan_payload_bits, sizeof snan);
  const double bad[] = {kNaN, -kNaN, kInf, -kInf, snan};
  for (int k = 0; k < kKindCount; ++k) {
    const Kind& kind = kinds()[k];
    for (int f = 0; f < kind.f64_count; ++f) {
      for (double v : bad) {
        CHECK_REJECT_TEXT(Reject::NotFinite, decodeWithF64(kind, kind.f64_offsets[f], v),
                          what(kind, "f64 at", kind.f64_offsets[f]));
      }
    }
  }
}

TEST(Packets, ReservedBitsComeBeforeNotFinite) {
  uint8_t b[kStarSampleBytes];
  encodeStarSample(sampleStar(), b, sizeof b);
  putF64(b + 13, kNaN);
  b[48] = 1;
  resealCrc(b, sizeof b);
  StarSample s{};
  CHECK_REJECT(Reject::ReservedBits, decodeStarSample(b, sizeof b, s));
}

// ---------------------------------------------------------------- step 9: norm and range

TEST(Packets, StarQuaternionNorm) {
  const WireQuat q = sampleStar().q_j2000_from_sensor;
  auto scaled = [&](double f) { return WireQuat{q.w * f, q.x * f, q.y * f, q.z * f}; };
  CHECK_REJECT(Reject::None, decodeStarWithQuat(scaled(1.0 + 0.9e-6)));
  CHECK_REJECT(Reject::None, decodeStarWithQuat(scaled(1.0 - 0.9e-6)));
  CHECK_REJECT(Reject::NonUnitQuaternion, decodeStarWithQuat(scaled(1.0 + 1.1e-6)));
  CHECK_REJECT(Reject::NonUnitQuaternion, decodeStarWithQuat(scaled(1.0 - 1.1e-6)));
  CHECK_REJECT(Reject::NonUnitQuaternion, decodeStarWithQuat(WireQuat{0.0, 0.0, 0.0, 0.0}));
  CHECK_REJECT(Reject::NonUnitQuaternion, decodeStarWithQuat(WireQuat{1e200, 0.0, 0.0, 0.0}));
  CHECK_REJECT(Reject::NonUnitQuaternion, decodeStarWithQuat(WireQuat{0.5, 0.5, 0.5, 0.4}));
  CHECK_REJECT(Reject::None, decodeStarWithQuat(WireQuat{-1.0, 0.0, 0.0, 0.0}));
  // NaN is NotFinite, not NonUnitQuaternion (step 8 before step 9).
  CHECK_REJECT(Reject::NotFinite, decodeStarWithQuat(WireQuat{kNaN, 0.0, 0.0, 0.0}));
  // The decoder does not normalise.
  StarSample s = sampleStar();
  s.q_j2000_from_sensor = scaled(1.0 + 0.5e-6);
  uint8_t b[kStarSampleBytes];
  encodeStarSample(s, b, sizeof b);
  StarSample d{};
  CHECK_REJECT(Reject::None, decodeStarSample(b, sizeof b, d));
  checkQuatBits(s.q_j2000_from_sensor, d.q_j2000_from_sensor);
}

TEST(Packets, GpsRanges) {
  const double v_ok[3] = {0.0, 7600.0, 0.0};
  const double r_ok[3] = {0.0, 0.0, 6.87e6};
  CHECK_REJECT(Reject::None, decodeGpsWith({6.2e6, 0.0, 0.0}, v_ok));  // bounds inclusive
  CHECK_REJECT(Reject::None, decodeGpsWith({0.0, -8.4e6, 0.0}, v_ok));
  CHECK_REJECT(Reject::OutOfRange, decodeGpsWith({6.19e6, 0.0, 0.0}, v_ok));
  CHECK_REJECT(Reject::OutOfRange, decodeGpsWith({0.0, 0.0, 8.41e6}, v_ok));
  CHECK_REJECT(Reject::OutOfRange, decodeGpsWith({0.0, 0.0, 0.0}, v_ok));
  CHECK_REJECT(Reject::OutOfRange, decodeGpsWith({1e300, 0.0, 0.0}, v_ok));  // overflow -> inf
  CHECK_REJECT(Reject::None, decodeGpsWith(r_ok, {0.0, 0.0, 1.0e4}));
  CHECK_REJECT(Reject::None, decodeGpsWith(r_ok, {0.0, 0.0, 0.0}));
  CHECK_REJECT(Reject::OutOfRange, decodeGpsWith(r_ok, {0.0, -1.00001e4, 0.0}));
  CHECK_REJECT(Reject::OutOfRange, decodeGpsWith(r_ok, {8e3, 8e3, 0.0}));
  CHECK_REJECT(Reject::NotFinite, decodeGpsWith(r_ok, {0.0, kInf, 0.0}));
}

// ---------------------------------------------------------------- faithful decoding

TEST(Packets, SensorInvalidIsNotADecodeError) {
  StarSample s = sampleStar();
  s.status = star_status::kSunInFov;  // no valid attitude
  s.stars_tracked = 0;
  s.q_j2000_from_sensor = WireQuat{1.0, 0.0, 0.0, 0.0};
  uint8_t b[kStarSampleBytes];
  encodeStarSample(s, b, sizeof b);
  StarSample d{};
  CHECK_REJECT(Reject::None, decodeStarSample(b, sizeof b, d));
  UNSIGNED_LONGS_EQUAL(star_status::kSunInFov, d.status);

  GpsFix g = sampleGps();
  g.status = 0;
  uint8_t gb[kGpsFixBytes];
  encodeGpsFix(g, gb, sizeof gb);
  GpsFix gd{};
  CHECK_REJECT(Reject::None, decodeGpsFix(gb, sizeof gb, gd));
  UNSIGNED_LONGS_EQUAL(0u, gd.status);
}

TEST(Packets, OutputUntouchedOnReject) {
  uint8_t b[kStarSampleBytes];
  encodeStarSample(sampleStar(), b, sizeof b);
  b[20] ^= 0x10u;
  StarSample s{};
  s.seq_count = 0xBEEF;
  s.t_s = -7.0;
  CHECK_REJECT(Reject::BadCrc, decodeStarSample(b, sizeof b, s));
  UNSIGNED_LONGS_EQUAL(0xBEEFu, s.seq_count);
  CHECK_EQUAL(-7.0, s.t_s);

  uint8_t gb[kGpsFixBytes];
  encodeGpsFix(sampleGps(), gb, sizeof gb);
  putF64(gb + 13, 1.0e7);  // radius out of range: rejected after the fields were read
  resealCrc(gb, sizeof gb);
  GpsFix g{};
  g.sats_used = 99;
  g.r_ecef_m[0] = 42.0;
  CHECK_REJECT(Reject::OutOfRange, decodeGpsFix(gb, sizeof gb, g));
  UNSIGNED_LONGS_EQUAL(99u, g.sats_used);
  CHECK_EQUAL(42.0, g.r_ecef_m[0]);
}

// ---------------------------------------------------------------- encoders

TEST(Packets, EncoderRefusals) {
  for (int k = 0; k < kKindCount; ++k) {
    const Kind& kind = kinds()[k];
    uint8_t b[256];
    UNSIGNED_LONGS_EQUAL(0u, kind.encodeSample(b, kind.size - 1));
    UNSIGNED_LONGS_EQUAL(0u, kind.encodeSample(nullptr, 256));
    UNSIGNED_LONGS_EQUAL(kind.size, kind.encodeSample(b, kind.size));
  }
  uint8_t b[256];
  StarSample s = sampleStar();
  s.head = static_cast<Head>(3);
  UNSIGNED_LONGS_EQUAL(0u, encodeStarSample(s, b, sizeof b));
  s = sampleStar();
  const double bad_times[] = {-1.0, kNaN, kInf, 4294967296.0};
  for (double t : bad_times) {
    s.t_s = t;
    UNSIGNED_LONGS_EQUAL(0u, encodeStarSample(s, b, sizeof b));
    GpsFix g = sampleGps();
    g.t_s = t;
    UNSIGNED_LONGS_EQUAL(0u, encodeGpsFix(g, b, sizeof b));
    AttitudeTm a = sampleAttitude();
    a.t_s = t;
    UNSIGNED_LONGS_EQUAL(0u, encodeAttitudeTm(a, b, sizeof b));
    DiagnosticsTm d = sampleDiagnostics();
    d.t_s = t;
    UNSIGNED_LONGS_EQUAL(0u, encodeDiagnosticsTm(d, b, sizeof b));
  }
}

TEST(Packets, SequenceCountWrapsAt14Bits) {
  StarSample s = sampleStar();
  s.seq_count = 16384 + 7;
  uint8_t b[kStarSampleBytes];
  encodeStarSample(s, b, sizeof b);
  UNSIGNED_LONGS_EQUAL(0xC007u, getU16(b + 2));
  StarSample d{};
  CHECK_REJECT(Reject::None, decodeStarSample(b, sizeof b, d));
  UNSIGNED_LONGS_EQUAL(7u, d.seq_count);
}

// ---------------------------------------------------------------- names

TEST(Packets, RejectNamesAreStable) {
  const char* expected[kRejectCount] = {"none",          "truncated",      "bad_header",
                                        "wrong_apid",    "length_mismatch", "bad_crc",
                                        "not_finite",    "non_unit_quaternion", "reserved_bits",
                                        "sensor_invalid", "out_of_order",  "stale",
                                        "out_of_range"};
  std::set<std::string> seen;
  for (int i = 0; i < kRejectCount; ++i) {
    const char* name = rejectName(static_cast<Reject>(i));
    STRCMP_EQUAL(expected[i], name);
    CHECK_TRUE(seen.insert(name).second);
    for (const char* c = name; *c != '\0'; ++c) CHECK_TRUE((*c >= 'a' && *c <= 'z') || *c == '_');
  }
  STRCMP_EQUAL("unknown", rejectName(Reject::kCount));
  STRCMP_EQUAL("unknown", rejectName(static_cast<Reject>(200)));
}

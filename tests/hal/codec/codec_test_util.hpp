// Helpers shared by the hal/codec tests: one description per packet type so that the generic
// robustness tests (truncation, bit flips, NaN, ...) run over all four.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

// CppUTest after the standard headers: its leak detector redefines new.
#include <CppUTest/TestHarness.h>

#include "codec/crc16.hpp"
#include "codec/packets.hpp"
#include "codec/space_packet.hpp"

namespace codec_test {

using lfe::Reject;

// Reasons compared by name: readable failure messages.
#define CHECK_REJECT(expected, actual) \
  STRCMP_EQUAL(lfe::hal::rejectName(expected), lfe::hal::rejectName(actual))
#define CHECK_REJECT_TEXT(expected, actual, text) \
  STRCMP_EQUAL_TEXT(lfe::hal::rejectName(expected), lfe::hal::rejectName(actual), (text).c_str())

inline uint64_t bitsOf(double v) {
  uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

inline bool sameBits(double a, double b) { return bitsOf(a) == bitsOf(b); }

// Recomputes the CRC of a packet of n octets in place (so that a deliberately wrong field is the
// only thing wrong).
inline void resealCrc(uint8_t* buf, size_t n) {
  lfe::hal::putU16(buf + n - 2, lfe::hal::crc16Ccitt(buf, n - 2));
}

// Realistic samples (the same as the first ICD examples).
inline lfe::StarSample sampleStar() {
  return lfe::StarSample{lfe::Head::A, 4242, 1400000000.25,
                         {0.5, 0.183012702, -0.683012702, 0.5}, 0x0011, 12};
}
inline lfe::GpsFix sampleGps() {
  return lfe::GpsFix{321,
                     1400000001.0,
                     {-2213829.887, 5215456.376, 3869830.997},
                     {-188.197, 4552.314, -6204.102},
                     0x01,
                     9};
}
inline lfe::hal::AttitudeTm sampleAttitude() {
  return lfe::hal::AttitudeTm{9876, 1400000000.5,
                              {0.653281482, -0.27059805, 0.653281482, 0.27059805},
                              7, 0x0007, 3, 1.2345678};
}
inline lfe::hal::DiagnosticsTm sampleDiagnostics() {
  return lfe::hal::DiagnosticsTm{9876, 1400000000.5, 7, 7,
                                 {6.060171014e-05, -1.512618685e-04, 2.133180197e-04},
                                 {-1.502922411e-05, 3.975472185e-05, 2.133180197e-05},
                                 {3.636102608e-05, -5.817764173e-05, 1.226578613e-04},
                                 {1234567, 1234501, 1230012, 123456},
                                 {0, 0, 0, 0, 0, 3, 0, 0, 0, 4466, 2, 1, 0, 0, 0, 0}};
}

// One packet type: a valid encoded sample, its decoder, and where its f64 fields are.
struct Kind {
  const char* name;
  uint16_t apid;
  size_t size;
  Reject (*decode)(const uint8_t*, size_t);
  size_t (*encodeSample)(uint8_t*, size_t);
  size_t f64_offsets[9];
  int f64_count;
};

inline Reject decodeStar(const uint8_t* b, size_t n) {
  lfe::StarSample s{};
  return lfe::hal::decodeStarSample(b, n, s);
}
inline Reject decodeGps(const uint8_t* b, size_t n) {
  lfe::GpsFix g{};
  return lfe::hal::decodeGpsFix(b, n, g);
}
inline Reject decodeAtt(const uint8_t* b, size_t n) {
  lfe::hal::AttitudeTm a{};
  return lfe::hal::decodeAttitudeTm(b, n, a);
}
inline Reject decodeDiag(const uint8_t* b, size_t n) {
  lfe::hal::DiagnosticsTm d{};
  return lfe::hal::decodeDiagnosticsTm(b, n, d);
}
inline size_t encStar(uint8_t* b, size_t c) { return lfe::hal::encodeStarSample(sampleStar(), b, c); }
inline size_t encGps(uint8_t* b, size_t c) { return lfe::hal::encodeGpsFix(sampleGps(), b, c); }
inline size_t encAtt(uint8_t* b, size_t c) { return lfe::hal::encodeAttitudeTm(sampleAttitude(), b, c); }
inline size_t encDiag(uint8_t* b, size_t c) {
  return lfe::hal::encodeDiagnosticsTm(sampleDiagnostics(), b, c);
}

constexpr int kKindCount = 4;
inline const Kind* kinds() {
  static const Kind table[kKindCount] = {
      {"star", 0x101, 51, decodeStar, encStar, {13, 21, 29, 37}, 4},
      {"gps", 0x110, 67, decodeGps, encGps, {13, 21, 29, 37, 45, 53}, 6},
      {"attitude", 0x120, 61, decodeAtt, encAtt, {13, 21, 29, 37, 51}, 5},
      {"diagnostics", 0x121, 169, decodeDiag, encDiag, {15, 23, 31, 39, 47, 55, 63, 71, 79}, 9},
  };
  return table;
}

inline std::string what(const Kind& k, const char* detail, size_t a = 0, size_t b = 0) {
  return std::string(k.name) + ": " + detail + " " + std::to_string(a) + " " + std::to_string(b);
}

}  // namespace codec_test

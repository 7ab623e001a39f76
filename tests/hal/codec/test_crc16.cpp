// CRC-16/CCITT-FALSE (hal/codec/crc16.hpp).
#include <cstdint>
#include <cstring>

// CppUTest after the standard headers: its leak detector redefines new.
#include <CppUTest/TestHarness.h>

#include "codec/crc16.hpp"

using lfe::hal::crc16Ccitt;

namespace {
// Bit-serial reference (the textbook definition), independent of the table.
uint16_t crcBitwise(const uint8_t* data, size_t len, uint16_t crc) {
  for (size_t i = 0; i < len; ++i) {
    crc = static_cast<uint16_t>(crc ^ (data[i] << 8));
    for (int b = 0; b < 8; ++b) {
      crc = static_cast<uint16_t>((crc & 0x8000u) ? ((crc << 1) ^ 0x1021u) : (crc << 1));
    }
  }
  return crc;
}
}  // namespace

TEST_GROUP(Crc16){};

TEST(Crc16, CatalogueCheckValue) {
  const char* text = "123456789";
  UNSIGNED_LONGS_EQUAL(0x29B1u, crc16Ccitt(reinterpret_cast<const uint8_t*>(text), 9));
  UNSIGNED_LONGS_EQUAL(0x29B1u, lfe::hal::kCrc16CheckValue);
}

// Vectors computed once, independently, with CPython's binascii.crc_hqx (same polynomial,
// non-reflected, init given), e.g. python3 -c "import binascii;
// print(hex(binascii.crc_hqx(bytes(range(256)), 0xFFFF)))"  -> 0x3fbd
TEST(Crc16, IndependentVectors) {
  uint8_t all_bytes[256];
  for (int i = 0; i < 256; ++i) all_bytes[i] = static_cast<uint8_t>(i);
  UNSIGNED_LONGS_EQUAL(0x3FBDu, crc16Ccitt(all_bytes, sizeof all_bytes));
  const char* fox = "The quick brown fox jumps over the lazy dog";
  UNSIGNED_LONGS_EQUAL(0x8FDDu, crc16Ccitt(reinterpret_cast<const uint8_t*>(fox), std::strlen(fox)));
  const uint8_t zeros[16] = {};
  UNSIGNED_LONGS_EQUAL(0x6A0Au, crc16Ccitt(zeros, sizeof zeros));
  // Same register with init 0 is CRC-16/XMODEM, catalogue check value 0x31C3.
  UNSIGNED_LONGS_EQUAL(0x31C3u, crc16Ccitt(reinterpret_cast<const uint8_t*>("123456789"), 9, 0));
}

TEST(Crc16, EmptyInputIsInit) {
  UNSIGNED_LONGS_EQUAL(0xFFFFu, crc16Ccitt(nullptr, 0));
  UNSIGNED_LONGS_EQUAL(0x1234u, crc16Ccitt(nullptr, 0, 0x1234u));
}

TEST(Crc16, ChainingEqualsOneShot) {
  const uint8_t* text = reinterpret_cast<const uint8_t*>("123456789");
  for (size_t split = 0; split <= 9; ++split) {
    const uint16_t first = crc16Ccitt(text, split);
    UNSIGNED_LONGS_EQUAL(0x29B1u, crc16Ccitt(text + split, 9 - split, first));
  }
}

TEST(Crc16, TableMatchesBitwiseReference) {
  uint8_t buf[300];
  uint32_t lcg = 12345u;
  for (size_t i = 0; i < sizeof buf; ++i) {
    lcg = lcg * 1664525u + 1013904223u;
    buf[i] = static_cast<uint8_t>(lcg >> 24);
  }
  for (size_t len = 0; len <= sizeof buf; len += 7) {
    UNSIGNED_LONGS_EQUAL(crcBitwise(buf, len, 0xFFFFu), crc16Ccitt(buf, len));
  }
}

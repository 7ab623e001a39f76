// CRC-16/CCITT-FALSE, table-driven, slicing-by-8. See crc16.hpp for the parameters.
#include "codec/crc16.hpp"

#include <array>

#include "common/portability.hpp"

namespace lfe::hal {
namespace {

constexpr size_t kSlices = 8;  // octets per step of the sliced loop
using CrcTables = std::array<std::array<uint16_t, 256>, kSlices>;

// tables[0][b]: the CRC register after shifting the byte b (in the top 8 bits) through 8 rounds
// from a zero register (the classic byte-wise table). tables[k][b]: the same followed by k zero
// octets, i.e. what b contributes to the register when k more octets come after it in the block.
constexpr CrcTables makeCrcTables() {
  CrcTables t{};
  for (uint32_t byte = 0; byte < 256u; ++byte) {
    uint32_t reg = byte << 8;
    for (int bit = 0; bit < 8; ++bit) {
      reg = ((reg & 0x8000u) != 0u) ? ((reg << 1) ^ kCrc16Poly) : (reg << 1);
    }
    t[0][byte] = static_cast<uint16_t>(reg & 0xFFFFu);
  }
  for (size_t k = 1; k < kSlices; ++k) {
    for (uint32_t byte = 0; byte < 256u; ++byte) {
      const uint32_t prev = t[k - 1][byte];
      t[k][byte] = static_cast<uint16_t>(((prev << 8) ^ t[0][prev >> 8]) & 0xFFFFu);
    }
  }
  return t;
}

constexpr CrcTables kCrcTables = makeCrcTables();

// One octet, byte-wise (the tail of a buffer shorter than a block).
constexpr uint16_t crcStep(uint16_t crc, uint8_t byte) {
  const uint32_t index = ((static_cast<uint32_t>(crc) >> 8) ^ byte) & 0xFFu;
  return static_cast<uint16_t>(((static_cast<uint32_t>(crc) << 8) ^ kCrcTables[0][index]) & 0xFFFFu);
}

// Eight octets at once. The CRC is linear: running p[0..7] from register c equals running
// p[0] ^ c_high, p[1] ^ c_low, p[2..7] from a zero register, which is the XOR of each octet's
// contribution with the number of octets after it (tables[7 - i]). The eight lookups do not
// depend on each other, only on c: one dependent step per block instead of eight.
constexpr uint16_t crcBlock(uint16_t crc, const uint8_t* p) {
  const uint32_t c = crc;
  const uint32_t r = static_cast<uint32_t>(kCrcTables[7][((c >> 8) ^ p[0]) & 0xFFu]) ^
                     kCrcTables[6][(c ^ p[1]) & 0xFFu] ^ kCrcTables[5][p[2]] ^ kCrcTables[4][p[3]] ^
                     kCrcTables[3][p[4]] ^ kCrcTables[2][p[5]] ^ kCrcTables[1][p[6]] ^
                     kCrcTables[0][p[7]];
  return static_cast<uint16_t>(r & 0xFFFFu);
}

// Compile-time self checks against the catalogue check value: the byte-wise step over all nine
// octets, and the sliced path (one block of eight, then one octet).
constexpr uint8_t kCheckString[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
constexpr uint16_t crcOfCheckStringBytewise() {
  uint16_t crc = kCrc16Init;
  for (size_t i = 0; i < 9u; ++i) crc = crcStep(crc, kCheckString[i]);
  return crc;
}
constexpr uint16_t crcOfCheckStringSliced() {
  return crcStep(crcBlock(kCrc16Init, kCheckString), kCheckString[8]);
}
static_assert(crcOfCheckStringBytewise() == kCrc16CheckValue, "CRC-16/CCITT-FALSE table is wrong");
static_assert(crcOfCheckStringSliced() == kCrc16CheckValue, "CRC-16/CCITT-FALSE sliced tables are wrong");

}  // namespace

uint16_t crc16Ccitt(const uint8_t* data, size_t len, uint16_t init) {
  uint16_t crc = init;
  size_t i = 0;
  for (; i + kSlices <= len; i += kSlices) crc = crcBlock(crc, data + i);  // len / 8 steps
  for (; i < len; ++i) crc = crcStep(crc, data[i]);                       // at most 7 more
  return crc;
}

}  // namespace lfe::hal

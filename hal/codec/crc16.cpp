// CRC-16/CCITT-FALSE, table-driven. See crc16.hpp for the parameters.
#include "codec/crc16.hpp"

#include <array>

#include "common/poison.hpp"

namespace lfe::hal {
namespace {

// Entry b = the CRC register after shifting the byte b (in the top 8 bits) through 8 rounds.
constexpr std::array<uint16_t, 256> makeCrcTable() {
  std::array<uint16_t, 256> table{};
  for (uint32_t byte = 0; byte < 256u; ++byte) {
    uint32_t reg = byte << 8;
    for (int bit = 0; bit < 8; ++bit) {
      reg = ((reg & 0x8000u) != 0u) ? ((reg << 1) ^ kCrc16Poly) : (reg << 1);
    }
    table[byte] = static_cast<uint16_t>(reg & 0xFFFFu);
  }
  return table;
}

constexpr std::array<uint16_t, 256> kCrcTable = makeCrcTable();

constexpr uint16_t crcStep(uint16_t crc, uint8_t byte) {
  const uint32_t index = ((static_cast<uint32_t>(crc) >> 8) ^ byte) & 0xFFu;
  return static_cast<uint16_t>(((static_cast<uint32_t>(crc) << 8) ^ kCrcTable[index]) & 0xFFFFu);
}

// Compile-time self check against the catalogue check value.
constexpr uint16_t crcOfCheckString() {
  const char text[] = "123456789";
  uint16_t crc = kCrc16Init;
  for (size_t i = 0; i < 9u; ++i) crc = crcStep(crc, static_cast<uint8_t>(text[i]));
  return crc;
}
static_assert(crcOfCheckString() == kCrc16CheckValue, "CRC-16/CCITT-FALSE table is wrong");

}  // namespace

uint16_t crc16Ccitt(const uint8_t* data, size_t len, uint16_t init) {
  uint16_t crc = init;
  for (size_t i = 0; i < len; ++i) crc = crcStep(crc, data[i]);
  return crc;
}

}  // namespace lfe::hal

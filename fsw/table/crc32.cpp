// CRC-32/ISO-HDLC, reflected, processed one nibble at a time (16-entry table: 64 bytes of rodata,
// two lookups per byte; a 3.3 kB table image takes a few microseconds).
#include "table/crc32.hpp"

#include "common/poison.hpp"

namespace lfe {

namespace {

// kNibble[i] = CRC register after shifting the 4-bit value i through the reflected polynomial
// 0xEDB88320 four times (i.e. the classic 256-entry table restricted to multiples of 16).
constexpr uint32_t kNibble[16] = {
    0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
    0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
    0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};

}  // namespace

uint32_t crc32Update(uint32_t reg, const uint8_t* data, size_t len) {
  uint32_t crc = reg;
  if (data == nullptr) {
    len = 0;
  }
  for (size_t i = 0; i < len; ++i) {
    crc ^= static_cast<uint32_t>(data[i]);
    crc = (crc >> 4) ^ kNibble[crc & 0x0Fu];
    crc = (crc >> 4) ^ kNibble[crc & 0x0Fu];
  }
  return crc;
}

uint32_t crc32(const uint8_t* data, size_t len) { return crc32Final(crc32Update(kCrc32Init, data, len)); }

}  // namespace lfe

// CRC-32/ISO-HDLC (the zlib / Ethernet crc32), used as the coefficient-table image trailer
// (docs/icd/coefficient-table.md, section CRC-32; requirement TBL-004).
//   width 32, poly 0x04C11DB7 (reflected 0xEDB88320), init 0xFFFFFFFF, refin = refout = true,
//   xorout 0xFFFFFFFF, check value crc32("123456789") = 0xCBF43926.
// Incremental form (the uplink checks an image in bounded slices over several cycles):
//   crc32(d, n) == crc32Final(crc32Update(crc32Update(kCrc32Init, d, k), d + k, n - k)).
#pragma once

#include <cstddef>
#include <cstdint>

namespace lfe {

constexpr uint32_t kCrc32CheckValue = 0xCBF43926u;  // crc32 of the 9 ASCII bytes "123456789"
constexpr uint32_t kCrc32Init = 0xFFFFFFFFu;        // register before the first octet

// The register after len more octets at data (nullptr allowed when len is 0).
uint32_t crc32Update(uint32_t reg, const uint8_t* data, size_t len);
// The CRC of everything fed so far.
constexpr uint32_t crc32Final(uint32_t reg) { return reg ^ 0xFFFFFFFFu; }

// CRC over len bytes at data (nullptr allowed when len is 0). Table-driven, 256-entry octet table.
uint32_t crc32(const uint8_t* data, size_t len);

}  // namespace lfe

// CRC-32/ISO-HDLC, reflected, processed one octet at a time with a 256-entry table built at compile
// time (1 KiB of rodata, one lookup per octet: about 6 instructions per octet, so that the
// uplink's 64-octet CRC slice per cycle stays within its few hundred instructions; the 16-entry
// nibble table it replaces cost about twice as much).
#include "table/crc32.hpp"

#include "common/portability.hpp"

namespace lfe {

namespace {

struct Crc32Table {
  uint32_t v[256];
};

// v[i] = CRC register after shifting the octet i through the reflected polynomial 0xEDB88320.
constexpr Crc32Table makeTable() {
  Crc32Table t{};
  for (uint32_t i = 0; i < 256u; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0u ? (c >> 1) ^ 0xEDB88320u : c >> 1;
    t.v[i] = c;
  }
  return t;
}

constexpr Crc32Table kTable = makeTable();
static_assert(kTable.v[1] == 0x77073096u && kTable.v[255] == 0x2D02EF8Du, "CRC-32 table");

}  // namespace

uint32_t crc32Update(uint32_t reg, const uint8_t* data, size_t len) {
  uint32_t crc = reg;
  if (data == nullptr) {
    len = 0;
  }
  for (size_t i = 0; i < len; ++i) {
    crc = (crc >> 8) ^ kTable.v[(crc ^ static_cast<uint32_t>(data[i])) & 0xFFu];
  }
  return crc;
}

uint32_t crc32(const uint8_t* data, size_t len) { return crc32Final(crc32Update(kCrc32Init, data, len)); }

}  // namespace lfe

// Shared by the uplink tests (tests/fsw/uplink, tests/hal/uplink): a valid table image, segment
// commands, and allocation-free in-memory ports that also build for the flight targets.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "table/table.hpp"
#include "uplink/table_service.hpp"

namespace uplink_test {

// A valid argument-of-latitude table (reference BC) with deterministic coefficients of Wang et al.'s
// magnitudes; window [1.4e9, 1.4e9 + 30 d).
inline lfe::CoefficientTable makeTable(uint16_t id, int harmonics, uint8_t mask) {
  lfe::CoefficientTable t;
  std::memset(&t, 0, sizeof t);
  t.table_id = id;
  t.created_gps_s = 1399990000u;
  t.valid_from_gps_s = 1400000000u;
  t.valid_until_gps_s = 1402592000u;
  t.reference = lfe::Pair::BC;
  t.phase_source = lfe::PhaseSource::ArgumentOfLatitude;
  t.harmonics = static_cast<uint8_t>(harmonics);
  t.set_mask = mask;
  t.ext_cover_start_rad = 0.0;
  t.ext_cover_length_rad = 6.283185307179586;
  uint32_t s = 12345u + id;
  for (int k = 0; k < lfe::kSetCount; ++k) {
    if (((mask >> k) & 1) == 0) continue;
    for (int ax = 0; ax < lfe::kAxisCount; ++ax) {
      lfe::AxisCoefficients& c = t.sets[k].axis[ax];
      s = s * 1103515245u + 12345u;
      c.a0_arcsec = static_cast<double>(static_cast<int>(s >> 16) % 4000) / 100.0 - 20.0;
      for (int n = 0; n < harmonics; ++n) {
        s = s * 1103515245u + 12345u;
        c.a_arcsec[n] = static_cast<double>(static_cast<int>(s >> 16) % 2000) / 100.0 / (n + 1);
        s = s * 1103515245u + 12345u;
        c.b_arcsec[n] = -static_cast<double>(static_cast<int>(s >> 16) % 2000) / 100.0 / (n + 1);
      }
    }
  }
  return t;
}

constexpr uint8_t kAllButBc = 0xFFu & static_cast<uint8_t>(~(1u << 2));

inline std::vector<uint8_t> makeImage(uint16_t id, int harmonics = 8, uint8_t mask = kAllButBc) {
  std::vector<uint8_t> img(lfe::kMaxTableImageSize);
  img.resize(lfe::encodeTable(makeTable(id, harmonics, mask), img.data(), img.size()));
  return img;
}

inline lfe::TableCommand loadCmd(uint16_t id, const std::vector<uint8_t>& img, size_t off, size_t len) {
  lfe::TableCommand c{};
  c.code = lfe::TcCode::Load;
  c.table_id = id;
  c.image_length = static_cast<uint16_t>(img.size());
  c.offset = static_cast<uint16_t>(off);
  c.length = static_cast<uint16_t>(len);
  c.data = img.data() + off;
  return c;
}

inline lfe::TableCommand simpleCmd(lfe::TcCode code, uint16_t id) {
  lfe::TableCommand c{};
  c.code = code;
  c.table_id = id;
  c.dump_segment_bytes = 256;
  return c;
}

}  // namespace uplink_test

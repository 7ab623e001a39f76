// Fuzz target: coefficient-table decoder/validator and encoder (fsw/table/table.hpp,
// docs/icd/coefficient-table.md). Properties:
//  T1 the status is inside TableStatus and has a name;
//  T2 an accepted image has the size its M and set mask imply, and the decoded table obeys the
//     validation rules (M <= 8, window ordered, reference a pair whose own set is absent, phase
//     source defined, coverage in range, every coefficient finite with each axis' sum of
//     magnitudes within kMaxAxisSumArcsec, absent sets and harmonics beyond M zero);
//  T3 encode(decode(image)) is the image octet for octet, and the encoder refuses a buffer one
//     octet short;
//  T4 every proper prefix is refused (a half-loaded table is never used).
// Each input runs twice: as given and with its CRC-32 trailer recomputed (see fuzz_packet.hpp).
#include <cmath>
#include <cstring>
#include <vector>

#include "fuzz_support.hpp"
#include "table/crc32.hpp"
#include "table/table.hpp"

using namespace lfe;

namespace {

constexpr double kTwoPi = 6.283185307179586;  // the double nearest 2 pi, as the validator's

bool allZero(const void* p, size_t n) {
  const auto* b = static_cast<const uint8_t*>(p);
  for (size_t i = 0; i < n; ++i) {
    if (b[i] != 0u) return false;
  }
  return true;
}

void checkAccepted(const uint8_t* data, size_t size, const CoefficientTable& t) {
  FUZZ_CHECK(t.harmonics <= kMaxHarmonics);  // T2
  FUZZ_CHECK(size == tableImageSize(t.harmonics, setCount(t.set_mask)));
  FUZZ_CHECK(t.valid_until_gps_s > t.valid_from_gps_s);
  FUZZ_CHECK(static_cast<int>(t.reference) < kPairCount);
  FUZZ_CHECK((t.set_mask & setBit(setOf(t.reference))) == 0u);
  FUZZ_CHECK(t.phase_source == PhaseSource::Time || t.phase_source == PhaseSource::ArgumentOfLatitude);
  FUZZ_CHECK(t.ext_cover_start_rad >= 0.0 && t.ext_cover_start_rad < kTwoPi);
  FUZZ_CHECK(t.ext_cover_length_rad > 0.0 && t.ext_cover_length_rad <= kTwoPi);
  for (int s = 0; s < kSetCount; ++s) {
    const bool present = (t.set_mask >> s) & 1u;
    for (int ax = 0; ax < kAxisCount; ++ax) {
      const AxisCoefficients& c = t.sets[s].axis[ax];
      if (!present) {
        FUZZ_CHECK(allZero(&c, sizeof c));
        continue;
      }
      double sum = std::fabs(static_cast<double>(c.a0_arcsec));
      FUZZ_CHECK(std::isfinite(c.a0_arcsec));
      for (int n = 0; n < kMaxHarmonics; ++n) {
        if (n >= t.harmonics) {
          FUZZ_CHECK(allZero(&c.a_arcsec[n], sizeof c.a_arcsec[n]) && allZero(&c.b_arcsec[n], sizeof c.b_arcsec[n]));
          continue;
        }
        FUZZ_CHECK(std::isfinite(c.a_arcsec[n]) && std::isfinite(c.b_arcsec[n]));
        sum += std::fabs(static_cast<double>(c.a_arcsec[n]));
        sum += std::fabs(static_cast<double>(c.b_arcsec[n]));
      }
      FUZZ_CHECK(sum <= kMaxAxisSumArcsec);
    }
  }
  std::vector<uint8_t> out(size);  // T3
  FUZZ_CHECK(encodeTable(t, out.data(), size - 1u) == 0u);
  FUZZ_CHECK(encodeTable(t, out.data(), size) == size);
  FUZZ_CHECK(std::memcmp(out.data(), data, size) == 0);
  CoefficientTable shorter{};  // T4 (here two prefixes; the replay driver runs many more)
  FUZZ_CHECK(decodeTable(data, size - 1u, shorter) != TableStatus::Ok);
  FUZZ_CHECK(decodeTable(data, size / 2u, shorter) != TableStatus::Ok);
}

void checkOnce(const uint8_t* data, size_t size) {
  CoefficientTable t;
  const TableStatus s = decodeTable(data, size, t);
  FUZZ_CHECK(static_cast<int>(s) < static_cast<int>(TableStatus::kCount));  // T1
  FUZZ_CHECK(std::strcmp(tableStatusName(s), "unknown") != 0);
  if (s == TableStatus::Ok) checkAccepted(data, size, t);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  checkOnce(data, size);
  if (size >= kTableHeaderSize + kTableCrcSize && size <= kMaxTableImageSize) {
    std::vector<uint8_t> sealed(data, data + size);
    const uint32_t crc = crc32(sealed.data(), size - kTableCrcSize);
    for (size_t i = 0; i < 4u; ++i) {
      sealed[size - 4u + i] = static_cast<uint8_t>(crc >> (24u - 8u * i));
    }
    checkOnce(sealed.data(), size);
  }
  return 0;
}

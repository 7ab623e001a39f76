// Fuzz target: CUC time code (hal/codec/cuc.hpp). The input's first 7 octets are a CUC T-field,
// its first 8 octets (when there are 8) also the bit pattern of a double time. Properties:
//  C1 CUC -> seconds: finite, in [0, 2^32], equal to getCuc of the same octets; 2^32 s only for
//     coarse 0xFFFFFFFF with fine >= 2^24 - 4 (correct rounding to the double grid of 2^-21 s
//     there: such a time is not encodable again, docs/design/verification.md "Findings");
//  C2 CUC -> seconds -> CUC is the identity for coarse < 2^29 s, and seconds -> CUC -> seconds
//     the identity for every other time that came from a CUC (the header's round-trip notes);
//  C3 seconds -> CUC succeeds iff 0 <= t < 2^32 (NaN fails), writes (0, 0) when it fails, gives a
//     fine field below 2^24, is within half a tick of t (exact from 2^28 s on), and encoding the
//     result's seconds again gives the same CUC (stable after the first encoding);
//  C4 secondsToCuc equals trySecondsToCuc where that succeeds and saturates otherwise.
#include <cmath>

#include "codec/cuc.hpp"
#include "codec/space_packet.hpp"
#include "fuzz_support.hpp"

using namespace lfe::hal;

namespace {

constexpr double kTwoPow32 = 4294967296.0;

void checkCucField(const uint8_t* p) {
  const uint32_t coarse = getU32(p);
  const uint32_t fine = getU24(p + 4);
  const double t = cucToSeconds(coarse, fine);
  FUZZ_CHECK(lfe::fuzz::sameBits(t, getCuc(p)));  // C1
  FUZZ_CHECK(std::isfinite(t) && t >= 0.0 && t <= kTwoPow32);
  if (t == kTwoPow32) {
    FUZZ_CHECK(coarse == 0xFFFFFFFFu && fine >= kCucFineTicksPerS - 4u);
    return;
  }
  uint32_t c2 = 1;
  uint32_t f2 = 1;
  FUZZ_CHECK(trySecondsToCuc(t, c2, f2));  // C2
  if (coarse < (1u << 29)) FUZZ_CHECK(c2 == coarse && f2 == fine);
  FUZZ_CHECK(lfe::fuzz::sameBits(cucToSeconds(c2, f2), t));
  FUZZ_CHECK(c2 - coarse <= 1u || coarse - c2 <= 1u);
}

void checkSeconds(double t) {
  uint32_t coarse = 7;
  uint32_t fine = 7;
  const bool ok = trySecondsToCuc(t, coarse, fine);
  FUZZ_CHECK(ok == (t >= 0.0 && t < kTwoPow32));  // C3
  uint32_t sc = 9;
  uint32_t sf = 9;
  secondsToCuc(t, sc, sf);
  if (!ok) {
    FUZZ_CHECK(coarse == 0u && fine == 0u);
    if (t > 0.0) {  // C4
      FUZZ_CHECK(sc == 0xFFFFFFFFu && sf == kCucFineMask);
    } else {
      FUZZ_CHECK(sc == 0u && sf == 0u);
    }
    return;
  }
  FUZZ_CHECK(sc == coarse && sf == fine);
  FUZZ_CHECK(fine < kCucFineTicksPerS);
  // Error in ticks, in long double (64-bit significand on x86-64: exact here) where available.
  const long double ticks = static_cast<long double>(coarse) * 16777216.0L + fine;
  const long double exact = static_cast<long double>(t) * 16777216.0L;
  FUZZ_CHECK(std::fabs(ticks - exact) <= 0.5L);
  const double back = cucToSeconds(coarse, fine);
  if (t >= 268435456.0) FUZZ_CHECK(lfe::fuzz::sameBits(back, t));  // 2^28 s: exact
  uint32_t c2 = 0;
  uint32_t f2 = 0;
  FUZZ_CHECK(trySecondsToCuc(back, c2, f2));
  FUZZ_CHECK(c2 == coarse && f2 == fine);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size >= kCucBytes) checkCucField(data);
  if (size >= 8u) {
    double t = 0.0;
    const uint64_t bits = getU64(data);
    std::memcpy(&t, &bits, sizeof t);
    checkSeconds(t);
  }
  return 0;
}

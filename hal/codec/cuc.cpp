// CUC time code conversions. See cuc.hpp for the format and the round-trip properties.
#include "codec/cuc.hpp"

#include "common/portability.hpp"

namespace lfe::hal {
namespace {
constexpr double kTwoPow24 = 16777216.0;               // fine ticks per second
constexpr double kTwoPowMinus24 = 1.0 / 16777216.0;    // exact: power of two
constexpr double kTwoPow32 = 4294967296.0;              // first time the coarse field cannot hold
}  // namespace

bool trySecondsToCuc(double t_s, uint32_t& coarse, uint32_t& fine24) {
  coarse = 0u;
  fine24 = 0u;
  // Written so that NaN fails the test.
  if (!(t_s >= 0.0 && t_s < kTwoPow32)) return false;
  const uint32_t whole_s = static_cast<uint32_t>(t_s);  // truncation = floor for t_s >= 0
  // t_s - floor(t_s) is exact in binary floating point, and so is the scaling by 2^24.
  const double ticks = (t_s - static_cast<double>(whole_s)) * kTwoPow24;  // in [0, 2^24)
  uint32_t fine = static_cast<uint32_t>(ticks);
  // Remainder is exact too (same binade or finer); no "+ 0.5" so no double rounding.
  const double remainder = ticks - static_cast<double>(fine);
  if (remainder >= 0.5) ++fine;
  uint32_t carry_s = 0u;
  if (fine >= kCucFineTicksPerS) {  // rounded up to the next whole second
    fine = 0u;
    carry_s = 1u;
  }
  // Rounds to 2^32 s: unreachable for binary64 (spacing near 2^32 is 2^-21 s), kept as a guard.
  if (carry_s != 0u && whole_s == 0xFFFFFFFFu) return false;
  coarse = whole_s + carry_s;
  fine24 = fine;
  return true;
}

void secondsToCuc(double t_s, uint32_t& coarse, uint32_t& fine24) {
  if (trySecondsToCuc(t_s, coarse, fine24)) return;
  if (t_s > 0.0) {  // too late (NaN and negative compare false)
    coarse = 0xFFFFFFFFu;
    fine24 = kCucFineMask;
  } else {
    coarse = 0u;
    fine24 = 0u;
  }
}

double cucToSeconds(uint32_t coarse, uint32_t fine24) {
  return static_cast<double>(coarse) + static_cast<double>(fine24 & kCucFineMask) * kTwoPowMinus24;
}

}  // namespace lfe::hal

// CUC time code (hal/codec/cuc.hpp).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

// CppUTest after the standard headers: its leak detector redefines new.
#include <CppUTest/TestHarness.h>

#include "codec/cuc.hpp"

using lfe::hal::cucToSeconds;
using lfe::hal::secondsToCuc;
using lfe::hal::trySecondsToCuc;

namespace {
uint64_t bitsOf(double v) {
  uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
void checkCuc(double t_s, uint32_t coarse, uint32_t fine) {
  uint32_t c = 7, f = 7;
  CHECK_TRUE(trySecondsToCuc(t_s, c, f));
  UNSIGNED_LONGS_EQUAL(coarse, c);
  UNSIGNED_LONGS_EQUAL(fine, f);
}
void checkRejected(double t_s) {
  uint32_t c = 7, f = 7;
  CHECK_FALSE(trySecondsToCuc(t_s, c, f));
  UNSIGNED_LONGS_EQUAL(0u, c);
  UNSIGNED_LONGS_EQUAL(0u, f);
}
}  // namespace

TEST_GROUP(Cuc){};

TEST(Cuc, KnownValues) {
  checkCuc(0.0, 0u, 0u);
  checkCuc(-0.0, 0u, 0u);
  checkCuc(1.5, 1u, 0x800000u);
  checkCuc(1400000000.25, 0x53724E00u, 0x400000u);  // 1400000000 = 0x53724E00
  checkCuc(1400000001.0, 0x53724E01u, 0u);
  checkCuc(std::ldexp(1.0, -24), 0u, 1u);                  // one tick
  checkCuc(std::ldexp(3.0, -24), 0u, 3u);
  checkCuc(4294967296.0 - std::ldexp(1.0, -21), 0xFFFFFFFFu, 0xFFFFF8u);  // last double < 2^32
}

TEST(Cuc, RoundsToNearestTick) {
  checkCuc(std::ldexp(1.0, -25) * 0.999, 0u, 0u);  // below half a tick
  checkCuc(std::ldexp(1.0, -25), 0u, 1u);          // tie: upward
  checkCuc(std::ldexp(3.0, -26), 0u, 1u);          // 0.75 tick
  checkCuc(10.0 + std::ldexp(5.0, -26), 10u, 1u);  // 1.25 ticks
  checkCuc(10.0 + std::ldexp(7.0, -26), 10u, 2u);  // 1.75 ticks
}

TEST(Cuc, CarryIntoCoarse) {
  checkCuc(1.0 - std::ldexp(1.0, -26), 1u, 0u);    // 0.99999998 s rounds to 1 s
  checkCuc(99.0 - std::ldexp(1.0, -25), 99u, 0u);  // exactly half a tick below 99 s: tie, up
  checkCuc(99.0 - std::ldexp(3.0, -26), 98u, 0xFFFFFFu);  // 0.75 tick below 99 s
}

TEST(Cuc, RejectsUnencodableTimes) {
  checkRejected(-1e-300);
  checkRejected(-1.0);
  checkRejected(4294967296.0);
  checkRejected(1e20);
  checkRejected(std::numeric_limits<double>::quiet_NaN());
  checkRejected(std::numeric_limits<double>::infinity());
  checkRejected(-std::numeric_limits<double>::infinity());
}

TEST(Cuc, SaturatingVariant) {
  uint32_t c = 7, f = 7;
  secondsToCuc(1.5, c, f);
  UNSIGNED_LONGS_EQUAL(1u, c);
  UNSIGNED_LONGS_EQUAL(0x800000u, f);
  secondsToCuc(-5.0, c, f);
  UNSIGNED_LONGS_EQUAL(0u, c);
  UNSIGNED_LONGS_EQUAL(0u, f);
  secondsToCuc(std::numeric_limits<double>::quiet_NaN(), c, f);
  UNSIGNED_LONGS_EQUAL(0u, c);
  UNSIGNED_LONGS_EQUAL(0u, f);
  secondsToCuc(5e9, c, f);
  UNSIGNED_LONGS_EQUAL(0xFFFFFFFFu, c);
  UNSIGNED_LONGS_EQUAL(0xFFFFFFu, f);
}

TEST(Cuc, DecodeKnownValues) {
  CHECK_EQUAL(1.5, cucToSeconds(1u, 0x800000u));
  CHECK_EQUAL(1400000000.25, cucToSeconds(0x53724E00u, 0x400000u));
  CHECK_EQUAL(std::ldexp(1.0, -24), cucToSeconds(0u, 1u));
  CHECK_EQUAL(1.0 - std::ldexp(1.0, -24), cucToSeconds(0u, 0xFFFFFFu));
  CHECK_EQUAL(2.0, cucToSeconds(2u, 0xFF000000u));  // only the low 24 bits of fine count
}

// double -> CUC -> double is the identity from 2^28 s on (every such double is a tick multiple).
TEST(Cuc, DoubleRoundTripIsExactFrom2Pow28) {
  uint64_t lcg = 88172645463325252ull;
  for (int i = 0; i < 20000; ++i) {
    lcg ^= lcg << 13;
    lcg ^= lcg >> 7;
    lcg ^= lcg << 17;
    // uniform in [2^28, 2^32), random low bits
    const double t_s = std::ldexp(1.0, 28) + static_cast<double>(lcg >> 11) * std::ldexp(1.0, -53) *
                                                 (4294967296.0 - std::ldexp(1.0, 28));
    uint32_t c = 0, f = 0;
    CHECK_TRUE(trySecondsToCuc(t_s, c, f));
    const double back = cucToSeconds(c, f);
    if (bitsOf(back) != bitsOf(t_s)) FAIL("double -> CUC -> double changed the value");
  }
}

// Below 2^28 s the encoder rounds (at most half a tick) and CUC -> double is exact, so
// CUC -> double -> CUC is the identity for coarse < 2^29 s.
TEST(Cuc, CucRoundTripIsExactBelow2Pow29) {
  uint64_t lcg = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < 20000; ++i) {
    lcg ^= lcg << 13;
    lcg ^= lcg >> 7;
    lcg ^= lcg << 17;
    const uint32_t coarse = static_cast<uint32_t>(lcg >> 35);  // < 2^29
    const uint32_t fine = static_cast<uint32_t>(lcg & 0xFFFFFFu);
    uint32_t c = 0, f = 0;
    CHECK_TRUE(trySecondsToCuc(cucToSeconds(coarse, fine), c, f));
    if (c != coarse || f != fine) FAIL("CUC -> double -> CUC changed the value");
    // and the encoder error bound for arbitrary doubles below 2^28
    const double t_s = static_cast<double>(lcg >> 36) + static_cast<double>(lcg & 0xFFFFFFFFull) *
                                                            std::ldexp(1.0, -32);
    CHECK_TRUE(trySecondsToCuc(t_s, c, f));
    const double err_s = cucToSeconds(c, f) - t_s;
    CHECK_TRUE(err_s <= std::ldexp(1.0, -25) && err_s > -std::ldexp(1.0, -25));
  }
}

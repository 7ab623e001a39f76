// Tests of fsw/math/trig (docs/design/math.md, MATH-xxx).
// Reference values: the host's long double libm (sinl, cosl, atanl, atan2l: 64-bit significand on
// x86-64, 113-bit on AArch64), i.e. 11+ bits beyond double, and spot-checked against mpmath at
// 256 bits (the hard reductions below carry mpmath values). Errors are in ulp of the exact value.
// The host double libm is measured the same way and printed for comparison.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

#include "math/trig.hpp"

#include <CppUTest/TestHarness.h>

using lfe::math::arcTan2;
using lfe::math::cosine;
using lfe::math::sinCos;
using lfe::math::sinCosSmall;
using lfe::math::sine;

namespace {

static_assert(std::numeric_limits<long double>::digits >= 64,
              "the references need a long double wider than double");

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long double kPiL = 3.141592653589793238462643383279502884L;

// |got - ref| in units of the last place of ref (ulp of a double of ref's magnitude).
double ulpError(double got, long double ref) {
  if (std::isnan(got) || std::isnan(ref)) {
    return (std::isnan(got) && std::isnan(ref)) ? 0.0 : 1e300;
  }
  if (ref == 0.0L) {
    return got == 0.0 ? 0.0 : 1e300;
  }
  int e = std::ilogb(ref);
  if (e < -1022) {
    e = -1022;  // subnormal range: fixed ulp 2^-1074
  }
  const long double ulp = std::ldexp(1.0L, e - 52);
  return static_cast<double>(std::fabs(static_cast<long double>(got) - ref) / ulp);
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct MaxError {
  double ulp = 0.0;
  double at = 0.0;
  double at2 = 0.0;
  void add(double e, double x, double y = 0.0) {
    if (e > ulp) {
      ulp = e;
      at = x;
      at2 = y;
    }
  }
};

struct SinCosStats {
  MaxError sin_ours, cos_ours, sin_libm, cos_libm;
  void add(double x) {
    double s = 0.0;
    double c = 0.0;
    sinCos(x, s, c);
    const long double xl = x;
    const long double s_ref = std::sin(xl);
    const long double c_ref = std::cos(xl);
    sin_ours.add(ulpError(s, s_ref), x);
    cos_ours.add(ulpError(c, c_ref), x);
    sin_libm.add(ulpError(std::sin(x), s_ref), x);
    cos_libm.add(ulpError(std::cos(x), c_ref), x);
  }
  void print(const char* what) const {
    std::printf("\n  %s: sinCos max error sin %.3f ulp (x = %.17g), cos %.3f ulp (x = %.17g);"
                " host libm sin %.3f, cos %.3f ulp\n",
                what, sin_ours.ulp, sin_ours.at, cos_ours.ulp, cos_ours.at, sin_libm.ulp,
                cos_libm.ulp);
  }
};

constexpr double kSinCosBoundUlp = 1.0;      // MATH-002
constexpr double kSmallBoundUlp = 0.51;      // MATH-004
constexpr double kAtan2BoundUlp = 2.0;       // MATH-006

// The cross builds (LFE_TEST_REDUCED_GRID, tests/CMakeLists.txt) run every tenth point of the
// dense grids below and a tenth of the random draws: under qemu-ppc the long double references
// (IBM double-double, in software) made these tests take ~260 of test_fsw_math's ~280 s. The grids
// keep their ranges and the edge points; the host runs them in full.
#ifdef LFE_TEST_REDUCED_GRID
constexpr int kGridStride = 10;
#else
constexpr int kGridStride = 1;
#endif

}  // namespace

TEST_GROUP(Trig){};

// MATH-002: dense grid of 2,000,001 points over [-2 pi, 2 pi] (the on-board phase range and its
// mirror), against sinl/cosl.
TEST(Trig, SinCosDenseGridWithinBound) {
  SinCosStats st;
  const int n = 2000000;
  for (int i = 0; i <= n; i += kGridStride) {
    st.add(-2.0 * lfe::math::kTwoPi / 2.0 + 2.0 * lfe::math::kTwoPi * static_cast<double>(i) / n);
  }
  st.print(kGridStride == 1 ? "MATH-002 [-2pi, 2pi], 2000001 points" : "MATH-002 [-2pi, 2pi], every 10th of 2000001 points");
  CHECK(st.sin_ours.ulp <= kSinCosBoundUlp);
  CHECK(st.cos_ours.ulp <= kSinCosBoundUlp);
}

// MATH-002: sparser points out to 1e5 rad: 300,000 uniform in [-1e5, 1e5] and 100,000 with
// log-uniform magnitude in [2^-26, 1e5] (fixed seeds: reproducible).
TEST(Trig, SinCosWideRangeWithinBound) {
  SinCosStats st;
  std::mt19937_64 rng(20240601u);
  std::uniform_real_distribution<double> uniform(-lfe::math::kTrigMaxArg_rad,
                                                 lfe::math::kTrigMaxArg_rad);
  for (int i = 0; i < 300000 / kGridStride; ++i) {
    st.add(uniform(rng));
  }
  std::uniform_real_distribution<double> log2_mag(-26.0, std::log2(lfe::math::kTrigMaxArg_rad));
  for (int i = 0; i < 100000 / kGridStride; ++i) {
    const double x = std::exp2(log2_mag(rng));
    st.add((i & 1) != 0 ? -x : x);
  }
  st.print(kGridStride == 1 ? "MATH-002 |x| <= 1e5, 400000 points" : "MATH-002 |x| <= 1e5, 40000 points");
  CHECK(st.sin_ours.ulp <= kSinCosBoundUlp);
  CHECK(st.cos_ours.ulp <= kSinCosBoundUlp);
}

// MATH-002: the hardest arguments for the reduction: for every k with |k pi/2| <= 1e5, the double
// nearest k pi/2 and its two neighbours on each side (the long double product may miss the
// nearest by one ulp; the five candidates contain it).
TEST(Trig, SinCosNearMultiplesOfHalfPiWithinBound) {
  SinCosStats st;
  const int k_max = static_cast<int>(lfe::math::kTrigMaxArg_rad / (kPiL / 2.0L));
  for (int k = -k_max; k <= k_max; k += (k > -k_max && k < k_max - kGridStride) ? kGridStride : 1) {
    const double x0 = static_cast<double>(static_cast<long double>(k) * (kPiL / 2.0L));
    double lo = x0;
    double hi = x0;
    st.add(x0);
    for (int j = 0; j < 2; ++j) {
      lo = std::nextafter(lo, -kInf);
      hi = std::nextafter(hi, kInf);
      st.add(lo);
      st.add(hi);
    }
  }
  st.print("MATH-002 near k pi/2, |k| <= 63661");
  CHECK(st.sin_ours.ulp <= kSinCosBoundUlp);
  CHECK(st.cos_ours.ulp <= kSinCosBoundUlp);
}

// MATH-002: hardest cases against mpmath (256 bits, 25 digits here), independent of the host
// libm. x = 45.553... is the double closest to a multiple of pi/2 below 1e5 (k = 29,
// |r| = 2^-60.5); the others are the same family (k = 58, 928, 1856) and k = 1.
TEST(Trig, SinCosHardestReductionsAgainstMpmath) {
  struct Case {
    double x;
    long double sin_ref;
    long double cos_ref;
  };
  const Case cases[] = {
      {45.553093477052, 1.0L, -6.189806365883577000150671e-19L},
      {91.106186954104, -1.237961273176715400030134e-18L, -1.0L},
      {1457.698991265664, 1.980738037082744640048215e-17L, 1.0L},
      {2915.397982531328, 3.96147607416548928009643e-17L, 1.0L},
      {1.5707963267948966, 1.0L, 6.12323399573676588613033e-17L},
  };
  for (const Case& cs : cases) {
    double s = 0.0;
    double c = 0.0;
    sinCos(cs.x, s, c);
    CHECK(ulpError(s, cs.sin_ref) <= kSinCosBoundUlp);
    CHECK(ulpError(c, cs.cos_ref) <= kSinCosBoundUlp);
  }
}

// MATH-003: special values. Expected values: sin 0 = 0 with the sign of 0 (C99 Annex F);
// cos 0 = 1; for |x| < 2^-26, sin x = x and cos x = 1 are the correctly rounded values;
// beyond kTrigMaxArg_rad and for non-finite x the documented result is NaN.
TEST(Trig, SinCosSpecialValues) {
  double s = 0.0;
  double c = 0.0;
  sinCos(0.0, s, c);
  CHECK(sameBits(s, 0.0));
  CHECK(sameBits(c, 1.0));
  sinCos(-0.0, s, c);
  CHECK(sameBits(s, -0.0));
  CHECK(sameBits(c, 1.0));
  const double tiny[] = {1e-300, -1e-300, 4.9406564584124654e-324, 2.2250738585072014e-308,
                         1e-9, -1.4e-8};
  for (double x : tiny) {
    sinCos(x, s, c);
    CHECK(sameBits(s, x));
    // cos x = 1 - x^2/2 + ..., correctly rounded from long double: 1, except 1 - 2^-53 for
    // 2^-26.5 < |x| < 2^-26 (here -1.4e-8).
    const long double xl = x;
    CHECK(sameBits(c, static_cast<double>(1.0L - 0.5L * xl * xl)));
  }
  sinCos(-1.4e-8, s, c);
  CHECK(sameBits(c, std::nextafter(1.0, 0.0)));  // hand: 0.5 * 1.96e-16 > 2^-54
  // Multiples of the double nearest pi/2 (products exact for k = 1, 2, 4), against sinl/cosl.
  const double half_pi_multiples[] = {lfe::math::kHalfPi, lfe::math::kPi, 3.0 * lfe::math::kHalfPi,
                                      lfe::math::kTwoPi, -lfe::math::kHalfPi, -lfe::math::kPi};
  for (double x : half_pi_multiples) {
    sinCos(x, s, c);
    CHECK(ulpError(s, std::sin(static_cast<long double>(x))) <= kSinCosBoundUlp);
    CHECK(ulpError(c, std::cos(static_cast<long double>(x))) <= kSinCosBoundUlp);
  }
  // The limit itself is inside the range; the next double is outside.
  const double x_max = lfe::math::kTrigMaxArg_rad;
  sinCos(x_max, s, c);
  CHECK(ulpError(s, std::sin(static_cast<long double>(x_max))) <= kSinCosBoundUlp);
  sinCos(-x_max, s, c);
  CHECK(ulpError(c, std::cos(static_cast<long double>(-x_max))) <= kSinCosBoundUlp);
  const double outside[] = {std::nextafter(x_max, kInf), -std::nextafter(x_max, kInf), 1e6, 1e300,
                            std::numeric_limits<double>::max(), kInf, -kInf, kNaN};
  for (double x : outside) {
    sinCos(x, s, c);
    CHECK(std::isnan(s));
    CHECK(std::isnan(c));
  }
}

// MATH-001: sine and cosine return exactly the two halves of sinCos.
TEST(Trig, SineAndCosineMatchSinCos) {
  std::mt19937_64 rng(7u);
  std::uniform_real_distribution<double> uniform(-100.0, 100.0);
  for (int i = 0; i < 10000; ++i) {
    const double x = uniform(rng);
    double s = 0.0;
    double c = 0.0;
    sinCos(x, s, c);
    CHECK(sameBits(s, sine(x)));
    CHECK(sameBits(c, cosine(x)));
  }
}

// MATH-004: sinCosSmall over [-0.02, 0.02]: 1,000,001 grid points against sinl/cosl.
TEST(Trig, SinCosSmallWithinBound) {
  MaxError es;
  MaxError ec;
  MaxError es_libm;
  const int n = 1000000;
  const double x_max = lfe::math::kSmallAngleMax_rad;
  for (int i = 0; i <= n; i += kGridStride) {
    const double x = -x_max + 2.0 * x_max * static_cast<double>(i) / n;
    double s = 0.0;
    double c = 0.0;
    sinCosSmall(x, s, c);
    const long double xl = x;
    es.add(ulpError(s, std::sin(xl)), x);
    ec.add(ulpError(c, std::cos(xl)), x);
    es_libm.add(ulpError(std::sin(x), std::sin(xl)), x);
  }
  std::printf("\n  MATH-004 sinCosSmall [-0.02, 0.02]: max error sin %.3f ulp (x = %.17g), "
              "cos %.3f ulp (x = %.17g); host libm sin %.3f ulp\n",
              es.ulp, es.at, ec.ulp, ec.at, es_libm.ulp);
  CHECK(es.ulp <= kSmallBoundUlp);
  CHECK(ec.ulp <= kSmallBoundUlp);
}

// MATH-005: outside [-0.02, 0.02] (and for NaN, tiny and signed zero) sinCosSmall gives exactly
// what sinCos gives; at the boundary the kernel is still used and within its bound.
TEST(Trig, SinCosSmallFallsBackToSinCos) {
  const double x_max = lfe::math::kSmallAngleMax_rad;
  const double xs[] = {std::nextafter(x_max, 1.0), -std::nextafter(x_max, 1.0), 0.5, -3.0, 1e4,
                       2e5, kInf, kNaN, 0.0, -0.0, 1e-10};
  for (double x : xs) {
    double s1 = 0.0;
    double c1 = 0.0;
    double s2 = 0.0;
    double c2 = 0.0;
    sinCosSmall(x, s1, c1);
    sinCos(x, s2, c2);
    CHECK(sameBits(s1, s2) || (std::isnan(s1) && std::isnan(s2)));
    CHECK(sameBits(c1, c2) || (std::isnan(c1) && std::isnan(c2)));
  }
  double s = 0.0;
  double c = 0.0;
  sinCosSmall(-0.0, s, c);
  CHECK(sameBits(s, -0.0));
  sinCosSmall(x_max, s, c);
  CHECK(ulpError(s, std::sin(static_cast<long double>(x_max))) <= kSmallBoundUlp);
  CHECK(ulpError(c, std::cos(static_cast<long double>(x_max))) <= kSmallBoundUlp);
}

// MATH-008: the atan(j/8) table. hi must be the double nearest atan(j/8) (reference: atanl,
// rounded to double) and within 1 ulp of the host's double atan; hi + lo must match atanl to the
// precision of long double.
TEST(Trig, AtanTableMatchesLibm) {
  using lfe::math::detail::kAtanEighthsHi_rad;
  using lfe::math::detail::kAtanEighthsLo_rad;
  for (int j = 0; j < lfe::math::detail::kAtanTableSize; ++j) {
    const long double ref = std::atan(static_cast<long double>(j) / 8.0L);
    CHECK(sameBits(kAtanEighthsHi_rad[j], static_cast<double>(ref)));
    CHECK(ulpError(kAtanEighthsHi_rad[j], std::atan(static_cast<double>(j) / 8.0)) <= 1.0);
    const long double sum = static_cast<long double>(kAtanEighthsHi_rad[j]) + kAtanEighthsLo_rad[j];
    CHECK(std::fabs(sum - ref) <= std::ldexp(ref, -62));
  }
}

namespace {
struct Atan2Stats {
  MaxError ours;
  MaxError libm;
  void add(double y, double x) {
    const long double ref = std::atan2(static_cast<long double>(y), static_cast<long double>(x));
    ours.add(ulpError(arcTan2(y, x), ref), y, x);
    libm.add(ulpError(std::atan2(y, x), ref), y, x);
  }
  void print(const char* what) const {
    std::printf("\n  %s: arcTan2 max error %.3f ulp (y = %.17g, x = %.17g); host libm %.3f ulp\n",
                what, ours.ulp, ours.at, ours.at2, libm.ulp);
  }
};
}  // namespace

// MATH-006: dense 2-D grid (y, x) = (i, j) / 200 for |i|, |j| <= 600, i.e. all four quadrants
// and both axes ((0, 0) excluded: MATH-007), against atan2l.
TEST(Trig, Atan2DenseGridWithinBound) {
  Atan2Stats st;
  for (int i = -600; i <= 600; ++i) {
    for (int j = -600; j <= 600; ++j) {
      if (i != 0 || j != 0) {
        st.add(i / 200.0, j / 200.0);
      }
    }
  }
  st.print("MATH-006 grid 1201 x 1201 over [-3, 3]^2");
  CHECK(st.ours.ulp <= kAtan2BoundUlp);
}

// MATH-006: random (y, x) with magnitudes from 2^-60 to 2^60 and all signs, plus ratios placed
// next to the kernel's breakpoints (3/32, (2j+1)/16, j/8, powers of two where t and atan t change
// binade), against atan2l.
TEST(Trig, Atan2RandomAndBreakpointsWithinBound) {
  Atan2Stats st;
  std::mt19937_64 rng(42u);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-60, 60);
  for (int i = 0; i < 600000; ++i) {
    st.add(std::ldexp(mantissa(rng), exponent(rng)), std::ldexp(mantissa(rng), exponent(rng)));
  }
  const double breakpoints[] = {0.09375, 0.0625, 0.1875, 0.3125, 0.4375, 0.5625, 0.6875, 0.8125,
                                0.9375, 0.125, 0.25, 0.5, 1.0, 0.03125, 0.015625, 0.0078125};
  std::uniform_real_distribution<double> offset(-1e-3, 1e-3);
  std::uniform_real_distribution<double> scale(0.5, 2.0);
  for (double b : breakpoints) {
    for (int i = 0; i < 20000; ++i) {
      const double x = scale(rng);
      const double y = b * (1.0 + offset(rng)) * x;
      const int quadrant = i & 7;
      const double sy = (quadrant & 1) != 0 ? -y : y;
      const double sx = (quadrant & 2) != 0 ? -x : x;
      if ((quadrant & 4) != 0) {
        st.add(sx, sy);  // |y| > |x|: the pi/2 - a branches
      } else {
        st.add(sy, sx);
      }
    }
  }
  st.print("MATH-006 random + breakpoints, 920000 points");
  CHECK(st.ours.ulp <= kAtan2BoundUlp);
}

// MATH-007: special values. Expected: C99 Annex F atan2 (exact multiples of the doubles nearest
// pi/4, pi/2, pi), except (+-0, +-0) -> y (documented); NaN in -> NaN out.
TEST(Trig, Atan2SpecialValues) {
  const double pi = lfe::math::kPi;
  const double half_pi = lfe::math::kHalfPi;
  const double quarter_pi = 0.78539816339744828;
  const double three_quarter_pi = 2.3561944901923448;
  struct Case {
    double y;
    double x;
    double expected;
  };
  const Case cases[] = {
      {0.0, 1.0, 0.0},          {-0.0, 1.0, -0.0},       {0.0, -1.0, pi},
      {-0.0, -1.0, -pi},        {1.0, 0.0, half_pi},     {1.0, -0.0, half_pi},
      {-1.0, 0.0, -half_pi},    {-1.0, -0.0, -half_pi},  {0.0, 0.0, 0.0},
      {-0.0, 0.0, -0.0},        {0.0, -0.0, 0.0},        {-0.0, -0.0, -0.0},
      {1.0, kInf, 0.0},         {-1.0, kInf, -0.0},      {1.0, -kInf, pi},
      {-1.0, -kInf, -pi},       {kInf, 1.0, half_pi},    {-kInf, -1.0, -half_pi},
      {kInf, kInf, quarter_pi}, {-kInf, kInf, -quarter_pi}, {kInf, -kInf, three_quarter_pi},
      {-kInf, -kInf, -three_quarter_pi}, {1.0, 1.0, quarter_pi}, {-2.0, -2.0, -three_quarter_pi},
      {3.0, -3.0, three_quarter_pi},     {1e308, 1e-308, half_pi}, {1e-308, 1e308, 0.0},
      {-1e-308, -1e308, -pi},
  };
  for (const Case& cs : cases) {
    const double got = arcTan2(cs.y, cs.x);
    if (!sameBits(got, cs.expected)) {
      std::printf("\n  arcTan2(%g, %g) = %.17g, expected %.17g\n", cs.y, cs.x, got, cs.expected);
    }
    CHECK(sameBits(got, cs.expected));
  }
  CHECK(std::isnan(arcTan2(kNaN, 1.0)));
  CHECK(std::isnan(arcTan2(1.0, kNaN)));
  CHECK(std::isnan(arcTan2(kNaN, kNaN)));
  CHECK(std::isnan(arcTan2(kNaN, 0.0)));
  CHECK(std::isnan(arcTan2(kInf, kNaN)));
  // Subnormal ratio: atan t = t, correctly rounded.
  CHECK(ulpError(arcTan2(1e-300, 1e10), std::atan2(1e-300L, 1e10L)) <= kAtan2BoundUlp);
}

// MATH-010: arcTanSmall is within 1 ulp of atanl for |t| <= 0.01 (dense grid), and beyond that it
// returns exactly arcTan2(t, 1); NaN gives NaN.
TEST_GROUP(TrigSmallAtan){};

TEST(TrigSmallAtan, KernelAndFallback) {
  double worst = 0.0;
  for (int i = -200000; i <= 200000; ++i) {
    const double t = lfe::math::kSmallAtanMax * i / 200000.0;
    if (t == 0.0) continue;
    worst = std::fmax(worst, ulpError(lfe::math::arcTanSmall(t), std::atan(static_cast<long double>(t))));
  }
  std::printf("\n  MATH-010 arcTanSmall [-0.01, 0.01]: max error %.3f ulp\n", worst);
  CHECK(worst <= 1.0);
  for (double t : {0.0100001, -0.5, 3.0, 1e10, -1e300}) {
    const double a = lfe::math::arcTanSmall(t), b = lfe::math::arcTan2(t, 1.0);
    CHECK(std::memcmp(&a, &b, sizeof a) == 0);
  }
  CHECK(std::isnan(lfe::math::arcTanSmall(std::nan(""))));
  DOUBLES_EQUAL(0.0, lfe::math::arcTanSmall(0.0), 0.0);
}

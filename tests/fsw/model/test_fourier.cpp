// Tests of fsw/model/fourier (docs/design/model.md, MDL-xxx).
// Reference values: direct evaluation of a0 + sum a_n cos(n u) + b_n sin(n u) with the host's
// long double libm (cosl, sinl: 11+ bits beyond double), each cos(n u) computed on its own.
// Coefficients are random with fixed seeds (reproducible), of Wang et al.'s magnitudes.
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

#include "math/trig.hpp"
#include "model/fourier.hpp"

#include <CppUTest/TestHarness.h>

using lfe::computeHarmonics;
using lfe::DatumSet;
using lfe::evaluateSets;
using lfe::Harmonics;
using lfe::kAxisCount;
using lfe::kMaxHarmonics;

namespace {

// The accuracy tests take references from a long double wider than double; where long double is
// double (32-bit ARM), they are left out (the host runs them) and the exactness tests still run.
#define LFE_TEST_HAVE_WIDE (LDBL_MANT_DIG >= 64)

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// MDL-002 bound on the recurrence: |cos(n u) - cos_nu[n-1]| and |sin ...| <= n * this.
constexpr double kHarmonicErrorPerOrder = 5.0e-16;
// MDL-004 bound: |model - direct| <= this * (|a0| + sum |a_n| + |b_n|). The sums run in binary32
// (unit roundoff u = 2^-24): each term a_n c_n + b_n s_n carries the rounding of c_n, s_n to
// binary32, of the products and of their sum (3 u of |a_n| + |b_n|), and each of the M - 1
// additions into the axis sum adds at most u of the sum of |terms|: (M + 2) u to first order, at
// most 10 u for M = 8. The second-order terms (below 100 x 2^-48 = 3.6e-13), the double
// recurrence (MDL-002, <= 4e-15) and the double a0 + S and conversion (~2e-16) are covered by the
// 1e-12. Derived, not measured: the measurement is printed below.
constexpr double kModelRelativeBound = (kMaxHarmonics + 2) / 16777216.0 + 1.0e-12;

DatumSet randomSet(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> offset(-40.0, 40.0);     // [arcsec] Wang et al. Figs 7-9
  std::uniform_real_distribution<double> harmonic(-20.0, 20.0);  // [arcsec]
  DatumSet set{};
  for (int axis = 0; axis < kAxisCount; ++axis) {
    set.axis[axis].a0_arcsec = offset(rng);
    for (int n = 0; n < kMaxHarmonics; ++n) {
      set.axis[axis].a_arcsec[n] = harmonic(rng);
      set.axis[axis].b_arcsec[n] = harmonic(rng);
    }
  }
  return set;
}

}  // namespace

TEST_GROUP(Fourier){};

#if LFE_TEST_HAVE_WIDE
// MDL-003: the arcsec -> rad factor is the double nearest pi/648000 (reference: long double pi).
TEST(Fourier, ArcsecFactorIsPiOver648000) {
  const long double exact = 3.141592653589793238462643383279502884L / 648000.0L;
  const long double half_ulp = std::ldexp(1.0L, std::ilogb(exact) - 53);
  CHECK(std::fabs(static_cast<long double>(lfe::kRadPerArcsec) - exact) <= half_ulp);
}
#endif

// MDL-003/MDL-004: each angle is the binary32 sum in the documented order, widened, a0 added in
// double and converted by one multiplication with kRadPerArcsec (expected value: the same
// operations written out here, from the harmonics' double values).
TEST(Fourier, ConversionIsOneMultiplication) {
  std::mt19937_64 rng(11u);
  const DatumSet set = randomSet(rng);
  const DatumSet* sets[1] = {&set};
  for (int m = 0; m <= kMaxHarmonics; ++m) {
    for (double u_rad : {0.9, 2.5, 4.1, 5.7}) {
      Harmonics h{};
      computeHarmonics(u_rad, m, h);
      double angles_rad[1][kAxisCount] = {};
      evaluateSets(sets, 1, h, angles_rad);
      for (int axis = 0; axis < kAxisCount; ++axis) {
        // Harmonic by harmonic from +0: sum = sum + (a_n c_n + b_n s_n), with c, s rounded to
        // binary32; the terms from m on are not added.
        const lfe::AxisCoefficients& co = set.axis[axis];
        volatile float sum = 0.0f;  // volatile: every step rounded to binary32 as written
        for (int n = 0; n < m; ++n) {
          const float c = static_cast<float>(h.cos_nu[n]);
          const float sn = static_cast<float>(h.sin_nu[n]);
          const float ac = co.a_arcsec[n] * c;
          const float bs = co.b_arcsec[n] * sn;
          const float term = ac + bs;
          sum = sum + term;
        }
        const double want =
            (static_cast<double>(co.a0_arcsec) + static_cast<double>(sum)) * lfe::kRadPerArcsec;
        CHECK(sameBits(want, angles_rad[0][axis]));
      }
    }
  }
}

// MDL-001: one sinCos gives harmonic 1 bit for bit; entries from m on are 0; m = 0 gives all 0.
TEST(Fourier, HarmonicsFirstOrderIsSinCosAndRestZero) {
  const double u_rad = 1.2345;
  double s = 0.0;
  double c = 0.0;
  lfe::math::sinCos(u_rad, s, c);
  for (int m = 0; m <= kMaxHarmonics; ++m) {
    Harmonics h{};
    computeHarmonics(u_rad, m, h);
    CHECK_EQUAL(m, h.m);
    if (m > 0) {
      CHECK(sameBits(c, h.cos_nu[0]));
      CHECK(sameBits(s, h.sin_nu[0]));
    }
    for (int n = m; n < kMaxHarmonics; ++n) {
      CHECK(sameBits(0.0, h.cos_nu[n]));
      CHECK(sameBits(0.0, h.sin_nu[n]));
    }
  }
  Harmonics h{};
  computeHarmonics(u_rad, kMaxHarmonics + 5, h);
  CHECK_EQUAL(kMaxHarmonics, h.m);
  computeHarmonics(u_rad, -1, h);
  CHECK_EQUAL(0, h.m);
}

// MDL-006: harmonics from a given phasor: harmonic 1 is the phasor bit for bit, and from sinCos(u)
// the result is computeHarmonics(u) bit for bit, for every m (entries from m on 0).
TEST(Fourier, HarmonicsFromPhasorMatchSinCosPath) {
  for (double u_rad : {0.0, 0.3, 1.2345, 3.0, 5.9}) {
    double s = 0.0;
    double c = 0.0;
    lfe::math::sinCos(u_rad, s, c);
    for (int m = -1; m <= kMaxHarmonics + 1; ++m) {
      Harmonics a{};
      Harmonics b{};
      computeHarmonics(u_rad, m, a);
      lfe::computeHarmonicsFromPhasor(c, s, m, b);
      CHECK_EQUAL(a.m, b.m);
      for (int n = 0; n < kMaxHarmonics; ++n) {
        CHECK(sameBits(a.cos_nu[n], b.cos_nu[n]));
        CHECK(sameBits(a.sin_nu[n], b.sin_nu[n]));
      }
    }
  }
  Harmonics h{};
  lfe::computeHarmonicsFromPhasor(0.6, 0.8, 3, h);
  CHECK(sameBits(0.6, h.cos_nu[0]));
  CHECK(sameBits(0.8, h.sin_nu[0]));
  CHECK(sameBits(0.0, h.cos_nu[3]));
}

// MDL-007: evaluateSetsFromPhasor is computeHarmonicsFromPhasor + evaluateSets bit for bit, for
// M = 0..8 and 0..4 sets (random coefficients and phasors); count outside 0..4 evaluates nothing.
TEST(Fourier, SetsFromPhasorMatchTwoSteps) {
  std::mt19937_64 rng(7u);
  std::uniform_real_distribution<double> phase(0.0, lfe::math::kTwoPi);
  DatumSet set[lfe::kMaxSetsPerCycle];
  const DatumSet* sets[lfe::kMaxSetsPerCycle];
  for (int k = 0; k < lfe::kMaxSetsPerCycle; ++k) {
    set[k] = randomSet(rng);
    sets[k] = &set[k];
  }
  for (int m = 0; m <= kMaxHarmonics; ++m) {
    for (int count = 0; count <= lfe::kMaxSetsPerCycle; ++count) {
      for (int i = 0; i < 50; ++i) {
        double s = 0.0;
        double c = 0.0;
        lfe::math::sinCos(phase(rng), s, c);
        Harmonics h{};
        lfe::computeHarmonicsFromPhasor(c, s, m, h);
        double two_steps[lfe::kMaxSetsPerCycle][kAxisCount] = {};
        double one_call[lfe::kMaxSetsPerCycle][kAxisCount] = {};
        evaluateSets(sets, count, h, two_steps);
        lfe::evaluateSetsFromPhasor(c, s, m, sets, count, one_call);
        CHECK(std::memcmp(two_steps, one_call, sizeof one_call) == 0);
      }
    }
  }
  double untouched[lfe::kMaxSetsPerCycle][kAxisCount] = {};
  lfe::evaluateSetsFromPhasor(1.0, 0.0, kMaxHarmonics, sets, lfe::kMaxSetsPerCycle + 1, untouched);
  CHECK(sameBits(0.0, untouched[0][0]));
}

// The cross builds (LFE_TEST_REDUCED_GRID, tests/CMakeLists.txt) run every tenth grid point and a
// tenth of the random values of u below: under qemu-ppc the long double references (IBM
// double-double, in software) made this runner take 96 s. The host runs the full sweeps.
#if LFE_TEST_HAVE_WIDE
#ifdef LFE_TEST_REDUCED_GRID
constexpr int kSweepStride = 10;
#else
constexpr int kSweepStride = 1;
#endif

// MDL-002: the recurrence error stays within n * 5e-16 for every n <= 8 over a dense grid of
// u in [0, 2 pi) (200,000 points), against cosl(n u), sinl(n u).
TEST(Fourier, HarmonicRecurrenceErrorBounded) {
  double max_err[kMaxHarmonics] = {};
  const int points = 200000;
  for (int i = 0; i < points; i += kSweepStride) {
    const double u_rad = lfe::math::kTwoPi * static_cast<double>(i) / points;
    Harmonics h{};
    computeHarmonics(u_rad, kMaxHarmonics, h);
    for (int n = 1; n <= kMaxHarmonics; ++n) {
      const long double nu = static_cast<long double>(n) * u_rad;
      const double ec = static_cast<double>(std::fabs(h.cos_nu[n - 1] - std::cos(nu)));
      const double es = static_cast<double>(std::fabs(h.sin_nu[n - 1] - std::sin(nu)));
      max_err[n - 1] = std::fmax(max_err[n - 1], std::fmax(ec, es));
    }
  }
  std::printf("\n  MDL-002 recurrence max |error| by order n = 1..8:");
  for (int n = 1; n <= kMaxHarmonics; ++n) {
    std::printf(" %.2e", max_err[n - 1]);
    CHECK(max_err[n - 1] <= n * kHarmonicErrorPerOrder);
  }
  std::printf("\n");
}
#endif

#if LFE_TEST_HAVE_WIDE
// MDL-004: the model equals direct evaluation with cosl/sinl for random coefficients, M = 0..8,
// 20,000 values of u each (u in [0, 2 pi) plus some outside, as the phase may come unwrapped),
// within (M + 2) * 2^-24 of the sum of |coefficients| (binary32 sums); up to four sets evaluated
// together.
TEST(Fourier, ModelMatchesDirectEvaluation) {
  std::mt19937_64 rng(2017u);
  std::uniform_real_distribution<double> phase(0.0, lfe::math::kTwoPi);
  std::uniform_real_distribution<double> phase_wide(-50.0, 50.0);
  double worst = 0.0;
  for (int m = 0; m <= kMaxHarmonics; ++m) {
    for (int trial = 0; trial < 4; ++trial) {
      DatumSet set[lfe::kMaxSetsPerCycle];
      const DatumSet* sets[lfe::kMaxSetsPerCycle];
      for (int k = 0; k < lfe::kMaxSetsPerCycle; ++k) {
        set[k] = randomSet(rng);
        sets[k] = &set[k];
      }
      const int count = 1 + trial;  // 1..4 sets in one pass
      for (int i = 0; i < 5000 / kSweepStride; ++i) {
        const double u_rad = (i % 10 == 0) ? phase_wide(rng) : phase(rng);
        Harmonics h{};
        computeHarmonics(u_rad, m, h);
        double angles_rad[lfe::kMaxSetsPerCycle][kAxisCount] = {};
        evaluateSets(sets, count, h, angles_rad);
        for (int k = 0; k < count; ++k) {
          for (int axis = 0; axis < kAxisCount; ++axis) {
            const lfe::AxisCoefficients& c = set[k].axis[axis];
            long double direct = c.a0_arcsec;
            double scale = std::fabs(c.a0_arcsec);
            for (int n = 1; n <= m; ++n) {
              const long double nu = static_cast<long double>(n) * u_rad;
              direct += c.a_arcsec[n - 1] * std::cos(nu) + c.b_arcsec[n - 1] * std::sin(nu);
              scale += std::fabs(c.a_arcsec[n - 1]) + std::fabs(c.b_arcsec[n - 1]);
            }
            direct *= lfe::kRadPerArcsec;
            scale *= lfe::kRadPerArcsec;
            const double rel = static_cast<double>(std::fabs(angles_rad[k][axis] - direct)) / scale;
            worst = std::fmax(worst, rel);
          }
        }
      }
    }
  }
  std::printf("\n  MDL-004 model vs direct evaluation: max |error| / sum|coefficients| = %.2e\n",
              worst);
  CHECK(worst <= kModelRelativeBound);
}
#endif

// MDL-004: the harmonics' order decides M: coefficients above h.m are never read, and a count of
// 0 or above kMaxSetsPerCycle writes nothing.
TEST(Fourier, HarmonicsOrderDecidesM) {
  std::mt19937_64 rng(5u);
  DatumSet a = randomSet(rng);
  DatumSet b = a;
  for (int axis = 0; axis < kAxisCount; ++axis) {
    for (int n = 3; n < kMaxHarmonics; ++n) {
      b.axis[axis].a_arcsec[n] = 3.0e38f;  // must not be read with M = 3
      b.axis[axis].b_arcsec[n] = -3.0e38f;
    }
  }
  const DatumSet* sa[1] = {&a};
  const DatumSet* sb[1] = {&b};
  Harmonics h{};
  computeHarmonics(0.7, 3, h);
  double ra[1][kAxisCount] = {}, rb[1][kAxisCount] = {};
  evaluateSets(sa, 1, h, ra);
  evaluateSets(sb, 1, h, rb);
  for (int axis = 0; axis < kAxisCount; ++axis) CHECK(sameBits(ra[0][axis], rb[0][axis]));
  double untouched[1][kAxisCount] = {{7.0, 7.0, 7.0}};
  evaluateSets(sa, 0, h, untouched);
  evaluateSets(sa, lfe::kMaxSetsPerCycle + 1, h, untouched);
  for (int axis = 0; axis < kAxisCount; ++axis) DOUBLES_EQUAL(7.0, untouched[0][axis], 0.0);
}

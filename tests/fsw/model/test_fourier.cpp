// Tests of fsw/model/fourier (docs/design/model.md, MDL-xxx).
// Reference values: direct evaluation of a0 + sum a_n cos(n u) + b_n sin(n u) with the host's
// long double libm (cosl, sinl: 11+ bits beyond double), each cos(n u) computed on its own.
// Coefficients are random with fixed seeds (reproducible), of the seed paper's magnitudes.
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
using lfe::evaluateModel;
using lfe::FourierModel;
using lfe::Harmonics;
using lfe::kAxisCount;
using lfe::kMaxHarmonics;
using lfe::loadModel;

namespace {

static_assert(std::numeric_limits<long double>::digits >= 64,
              "the references need a long double wider than double");

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// MDL-002 bound on the recurrence: |cos(n u) - cos_nu[n-1]| and |sin ...| <= n * this.
constexpr double kHarmonicErrorPerOrder = 5.0e-16;
// MDL-004 bound: |model - direct| <= this * (|a0| + sum |a_n| + |b_n|).
constexpr double kModelRelativeBound = 1.0e-15;

DatumSet randomSet(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> offset(-40.0, 40.0);     // [arcsec] seed Figs 7-9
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

// MDL-003: the arcsec -> rad factor is the double nearest pi/648000 (reference: long double pi).
TEST(Fourier, ArcsecFactorIsPiOver648000) {
  const long double exact = 3.141592653589793238462643383279502884L / 648000.0L;
  const long double half_ulp = std::ldexp(1.0L, std::ilogb(exact) - 53);
  CHECK(std::fabs(static_cast<long double>(lfe::kRadPerArcsec) - exact) <= half_ulp);
}

// MDL-003: loadModel converts each used coefficient by one multiplication with kRadPerArcsec
// (expected value: the same product computed here), zeroes harmonics from m on, clamps m.
TEST(Fourier, LoadModelConvertsAndZeroesUnused) {
  std::mt19937_64 rng(11u);
  const DatumSet set = randomSet(rng);
  for (int m = -2; m <= kMaxHarmonics + 2; ++m) {
    FourierModel model{};
    loadModel(set, m, model);
    const int m_used = m < 0 ? 0 : (m > kMaxHarmonics ? kMaxHarmonics : m);
    CHECK_EQUAL(m_used, model.m);
    for (int axis = 0; axis < kAxisCount; ++axis) {
      CHECK(sameBits(set.axis[axis].a0_arcsec * lfe::kRadPerArcsec, model.a0_rad[axis]));
      for (int n = 0; n < kMaxHarmonics; ++n) {
        const double a = n < m_used ? set.axis[axis].a_arcsec[n] * lfe::kRadPerArcsec : 0.0;
        const double b = n < m_used ? set.axis[axis].b_arcsec[n] * lfe::kRadPerArcsec : 0.0;
        CHECK(sameBits(a, model.a_rad[axis][n]));
        CHECK(sameBits(b, model.b_rad[axis][n]));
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

// MDL-002: the recurrence error stays within n * 5e-16 for every n <= 8 over a dense grid of
// u in [0, 2 pi) (200,000 points), against cosl(n u), sinl(n u).
TEST(Fourier, HarmonicRecurrenceErrorBounded) {
  double max_err[kMaxHarmonics] = {};
  const int points = 200000;
  for (int i = 0; i < points; ++i) {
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

// MDL-004: the model equals direct evaluation with cosl/sinl for random coefficients, M = 0..8,
// 20,000 values of u each (u in [0, 2 pi) plus some outside, as the phase may come unwrapped),
// within 1e-15 of the sum of |coefficients|.
TEST(Fourier, ModelMatchesDirectEvaluation) {
  std::mt19937_64 rng(2017u);
  std::uniform_real_distribution<double> phase(0.0, lfe::math::kTwoPi);
  std::uniform_real_distribution<double> phase_wide(-50.0, 50.0);
  double worst = 0.0;
  for (int m = 0; m <= kMaxHarmonics; ++m) {
    for (int trial = 0; trial < 4; ++trial) {
      const DatumSet set = randomSet(rng);
      FourierModel model{};
      loadModel(set, m, model);
      for (int i = 0; i < 5000; ++i) {
        const double u_rad = (i % 10 == 0) ? phase_wide(rng) : phase(rng);
        Harmonics h{};
        computeHarmonics(u_rad, m, h);
        double angles_rad[kAxisCount] = {};
        evaluateModel(model, h, angles_rad);
        for (int axis = 0; axis < kAxisCount; ++axis) {
          long double direct = model.a0_rad[axis];
          double scale = std::fabs(model.a0_rad[axis]);
          for (int n = 1; n <= m; ++n) {
            const long double nu = static_cast<long double>(n) * u_rad;
            direct += model.a_rad[axis][n - 1] * std::cos(nu) +
                      model.b_rad[axis][n - 1] * std::sin(nu);
            scale += std::fabs(model.a_rad[axis][n - 1]) + std::fabs(model.b_rad[axis][n - 1]);
          }
          const double rel = static_cast<double>(std::fabs(angles_rad[axis] - direct)) / scale;
          worst = std::fmax(worst, rel);
        }
      }
    }
  }
  std::printf("\n  MDL-004 model vs direct evaluation: max |error| / sum|coefficients| = %.2e\n",
              worst);
  CHECK(worst <= kModelRelativeBound);
}

// MDL-004: M = 0 gives a0 exactly; a model with more harmonics than h uses only h.m of them.
TEST(Fourier, ModelUsesMinimumOfModelAndHarmonicsOrder) {
  std::mt19937_64 rng(5u);
  const DatumSet set = randomSet(rng);
  FourierModel model0{};
  loadModel(set, 0, model0);
  Harmonics h{};
  computeHarmonics(0.7, 0, h);
  double angles_rad[kAxisCount] = {};
  evaluateModel(model0, h, angles_rad);
  for (int axis = 0; axis < kAxisCount; ++axis) {
    CHECK(sameBits(model0.a0_rad[axis], angles_rad[axis]));
  }
  FourierModel model8{};
  loadModel(set, 8, model8);
  FourierModel model3{};
  loadModel(set, 3, model3);
  computeHarmonics(0.7, 3, h);
  double angles8_rad[kAxisCount] = {};
  double angles3_rad[kAxisCount] = {};
  evaluateModel(model8, h, angles8_rad);
  evaluateModel(model3, h, angles3_rad);
  for (int axis = 0; axis < kAxisCount; ++axis) {
    CHECK(sameBits(angles3_rad[axis], angles8_rad[axis]));
  }
}

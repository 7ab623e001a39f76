// Fourier model evaluation (docs/design/model.md). Plain loops over fixed arrays: the model is
// evaluated for up to four datum sets per cycle, so it is kept free of Eigen and of branches
// inside the sums.
#include "model/fourier.hpp"
#include "model/fourier_lanes.hpp"

#include <cmath>

#include "common/hot.hpp"
#include "math/trig.hpp"

#include "common/poison.hpp"

namespace lfe {
namespace {

int clampHarmonics(int m) {
  if (m < 0) {
    return 0;
  }
  return m > kMaxHarmonics ? kMaxHarmonics : m;
}

}  // namespace

void computeHarmonics(double u_rad, int m, Harmonics& h) {
  if (clampHarmonics(m) == 0) {
    computeHarmonicsFromPhasor(1.0, 0.0, m, h);  // the model is a constant: no sinCos needed
    return;
  }
  double s1 = 0.0;
  double c1 = 0.0;
  math::sinCos(u_rad, s1, c1);
  computeHarmonicsFromPhasor(c1, s1, m, h);
}

namespace {

// computeHarmonicsFromPhasor, inline where the cycle evaluates the sets straight from the phasor.
LFE_HOT_INLINE void harmonicsFromPhasor(double c1, double s1, int m, Harmonics& h) {
  h.m = clampHarmonics(m);
  for (int n = h.m; n < kMaxHarmonics; ++n) {
    h.cos_nu[n] = 0.0;
    h.sin_nu[n] = 0.0;
  }
  if (h.m == 0) {
    return;
  }
  h.cos_nu[0] = c1;
  h.sin_nu[0] = s1;
  // Angle addition: e^{i(n+1)u} = e^{inu} e^{iu}, a rotation by u per step. Each step adds at most
  // a few ulp and does not amplify earlier errors (|e^{iu}| = 1), so the error grows linearly in
  // n. The Chebyshev form cos((n+1)u) = 2 cos u cos nu - cos((n-1)u) is cheaper but carries a
  // rounding from step j into step n with the factor sin((n-j)u)/sin(u), up to n - j, so its error
  // grows as n^2: not used.
  // The recurrence on the two lanes (cos, sin) of a GCC vector: lane 0 is c_n c1 + s_n (-s1),
  // lane 1 s_n c1 + c_n s1, the same products and sums in the same order as the scalar form
  // (c_n c1 - s_n s1 and s_n c1 + c_n s1: x + (-y) and x - y round identically, as do
  // s_n (-s1) and -(s_n s1)); lane-wise IEEE, so every target rounds identically.
  typedef double Pair2 __attribute__((vector_size(16)));
  const Pair2 rot_c = {c1, c1};
  const Pair2 rot_s = {-s1, s1};
  Pair2 z = {c1, s1};  // (cos nu, sin nu), kept in a register: the stores cannot alias it
  if (h.m == kMaxHarmonics) {
LFE_UNROLL(8)
    for (int n = 1; n < kMaxHarmonics; ++n) {
      const Pair2 swapped = {z[1], z[0]};
      z = z * rot_c + swapped * rot_s;
      h.cos_nu[n] = z[0];
      h.sin_nu[n] = z[1];
    }
    return;
  }
  for (int n = 1; n < h.m; ++n) {
    const Pair2 swapped = {z[1], z[0]};
    z = z * rot_c + swapped * rot_s;
    h.cos_nu[n] = z[0];
    h.sin_nu[n] = z[1];
  }
}

}  // namespace

void computeHarmonicsFromPhasor(double c1, double s1, int m, Harmonics& h) {
  harmonicsFromPhasor(c1, s1, m, h);
}

namespace {

using namespace model_detail;

// A set with m < 8 harmonics: the coefficients below m copied into zero-filled lanes (those above
// m are not read), then the same sums (the zero lanes add exact zeros: the same bits as the full
// evaluation of a table whose coefficients above m are 0).
void evaluatePartial(const DatumSet& set, int m, const Lanes4& h, double out_rad[kAxisCount]) {
  F4 lanes[kAxisCount];
  for (int axis = 0; axis < kAxisCount; ++axis) {
    const AxisCoefficients& x = set.axis[axis];
    Coefficient a[kMaxHarmonics] = {};
    Coefficient b[kMaxHarmonics] = {};
    for (int n = 0; n < m && n < kMaxHarmonics; ++n) {
      a[n] = x.a_arcsec[n];
      b[n] = x.b_arcsec[n];
    }
    lanes[axis] = axisLanes(load4(&a[0]), load4(&a[4]), load4(&b[0]), load4(&b[4]), h);
  }
  finish(lanes[0], lanes[1], lanes[2], set, out_rad);
}

// Harmonics (double, n = 1..8 at index 0..7) to binary32 lanes, one rounding each; entries from m
// on are taken as 0 whatever the arrays hold.
__attribute__((always_inline)) inline void toLanes(const double* cos_nu, const double* sin_nu,
                                                   int m, Lanes4& out) {
  for (int g = 0; g < 2; ++g) {
    for (int l = 0; l < 4; ++l) {
      const int n = 4 * g + l;
      out.c[g][l] = n < m ? static_cast<float>(cos_nu[n]) : 0.0f;
      out.s[g][l] = n < m ? static_cast<float>(sin_nu[n]) : 0.0f;
    }
  }
}

// Every set of the cycle over one Lanes4.
LFE_HOT_INLINE void evaluateAll(const DatumSet* const* sets, int count, int m, const Lanes4& h,
                                double (*angles_rad)[kAxisCount]) {
  if (m == kMaxHarmonics) {
    for (int k = 0; k < count; ++k) {
      evaluateFull(*sets[k], h, angles_rad[k]);
    }
    return;
  }
  for (int k = 0; k < count; ++k) {
    evaluatePartial(*sets[k], m, h, angles_rad[k]);
  }
}

}  // namespace

void evaluateSets(const DatumSet* const* sets, int count, const Harmonics& h,
                  double (*angles_rad)[kAxisCount]) {
  if (count < 0 || count > kMaxSetsPerCycle) {
    return;  // more than a cycle can need: nothing is evaluated
  }
  const int m = clampHarmonics(h.m);
  Lanes4 lanes;
  toLanes(h.cos_nu, h.sin_nu, m, lanes);
  evaluateAll(sets, count, m, lanes, angles_rad);
}

double angleBoundRad(const DatumSet& set, int m) {
  const int mm = clampHarmonics(m);
  double sum = 0.0;
  for (int axis = 0; axis < kAxisCount; ++axis) {
    const AxisCoefficients& x = set.axis[axis];
    sum += std::fabs(wide(x.a0_arcsec));
    for (int n = 0; n < mm; ++n) {
      sum += std::fabs(wide(x.a_arcsec[n])) + std::fabs(wide(x.b_arcsec[n]));
    }
  }
  return sum * kRadPerArcsec * (1.0 + 1e-6);
}

void evaluateSetsFromPhasor(double c1, double s1, int m, const DatumSet* const* sets, int count,
                            double (*angles_rad)[kAxisCount]) {
  model_detail::evaluateSetsHot(c1, s1, m, sets, count, angles_rad);
}

namespace model_detail {

void evaluateSetsFromPhasorAnyM(double c1, double s1, int m, const DatumSet* const* sets,
                                int count, double (*angles_rad)[kAxisCount]) {
  // MDL-007 by construction: the two steps themselves (evaluateSets checks count).
  Harmonics h;  // local, not handed out: the compiler keeps what it can in registers
  harmonicsFromPhasor(c1, s1, m, h);
  evaluateSets(sets, count, h, angles_rad);
}

}  // namespace model_detail
}  // namespace lfe

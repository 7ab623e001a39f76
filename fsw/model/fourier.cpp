// Fourier model evaluation (docs/design/model.md). Plain loops over fixed arrays: the model is
// evaluated for up to four datum sets per cycle, so it is kept free of Eigen and of branches
// inside the sums.
#include "model/fourier.hpp"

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

// Two running sums per axis, the odd-indexed and the even-indexed harmonics, as the two lanes of a
// GCC vector (vector_size(16): two doubles). Vector extensions are lane-wise IEEE arithmetic:
// on x86-64 they become SSE2 instructions, on targets without double SIMD (Cortex-M7, PowerPC
// e500/750) GCC lowers them to the same scalar operations in the same order, so every target
// rounds identically. The summation order is fixed here in the source:
//   angle = a0 + (sum over n = 1, 3, 5, ... + sum over n = 2, 4, 6, ...)
typedef double Lanes __attribute__((vector_size(16)));

__attribute__((always_inline)) inline Lanes load2(const double* p) {
  Lanes v;
  __builtin_memcpy(&v, p, sizeof v);  // unaligned load of p[0], p[1]
  return v;
}

// Two table coefficients (binary32, format v2) widened to double: exact, so the sums below are
// the double sums of the table's numbers, as before the format change. (Measured with callgrind:
// __builtin_convertvector of a two-float vector costs more here than the two conversions.)
__attribute__((always_inline)) inline Lanes load2(const Coefficient* p) {
  const Lanes v = {static_cast<double>(p[0]), static_cast<double>(p[1])};
  return v;
}

__attribute__((always_inline)) inline double wide(Coefficient c) { return static_cast<double>(c); }

// Inline: with m = kMaxHarmonics known at the call, the harmonic loop is unrolled.
LFE_HOT_INLINE void evaluateOne(const DatumSet& set, const Harmonics& h, int m,
                                double out_rad[kAxisCount]) {
  const AxisCoefficients& y = set.axis[0];
  const AxisCoefficients& r = set.axis[1];
  const AxisCoefficients& p = set.axis[2];
  Lanes acc_y = {0.0, 0.0}, acc_r = {0.0, 0.0}, acc_p = {0.0, 0.0};
  int n = 0;
LFE_UNROLL(4)
  for (; n + 1 < m; n += 2) {
    const Lanes c = load2(&h.cos_nu[n]);
    const Lanes s = load2(&h.sin_nu[n]);
    acc_y += load2(&y.a_arcsec[n]) * c + load2(&y.b_arcsec[n]) * s;
    acc_r += load2(&r.a_arcsec[n]) * c + load2(&r.b_arcsec[n]) * s;
    acc_p += load2(&p.a_arcsec[n]) * c + load2(&p.b_arcsec[n]) * s;
  }
  if (n < m) {  // odd M: the last harmonic joins lane 0
    acc_y[0] += wide(y.a_arcsec[n]) * h.cos_nu[n] + wide(y.b_arcsec[n]) * h.sin_nu[n];
    acc_r[0] += wide(r.a_arcsec[n]) * h.cos_nu[n] + wide(r.b_arcsec[n]) * h.sin_nu[n];
    acc_p[0] += wide(p.a_arcsec[n]) * h.cos_nu[n] + wide(p.b_arcsec[n]) * h.sin_nu[n];
  }
  out_rad[0] = (wide(y.a0_arcsec) + (acc_y[0] + acc_y[1])) * kRadPerArcsec;
  out_rad[1] = (wide(r.a0_arcsec) + (acc_r[0] + acc_r[1])) * kRadPerArcsec;
  out_rad[2] = (wide(p.a0_arcsec) + (acc_p[0] + acc_p[1])) * kRadPerArcsec;
}

// evaluateSets, inline in both entry points.
LFE_HOT_INLINE void evaluateAll(const DatumSet* const* sets, int count, const Harmonics& h,
                                double (*angles_rad)[kAxisCount]) {
  if (count < 0 || count > kMaxSetsPerCycle) {
    return;  // more than a cycle can need: nothing is evaluated
  }
  const int m = clampHarmonics(h.m);
  if (m == kMaxHarmonics) {  // the flight tables' M: the same sums, with the loop unrolled
    for (int k = 0; k < count; ++k) {
      evaluateOne(*sets[k], h, kMaxHarmonics, angles_rad[k]);
    }
    return;
  }
  for (int k = 0; k < count; ++k) {
    evaluateOne(*sets[k], h, m, angles_rad[k]);
  }
}

}  // namespace

void evaluateSets(const DatumSet* const* sets, int count, const Harmonics& h,
                  double (*angles_rad)[kAxisCount]) {
  evaluateAll(sets, count, h, angles_rad);
}

namespace {

// evaluateOne for M = kMaxHarmonics with the harmonics as the lane pairs the sums load,
// c[j] = (cos_nu[2j], cos_nu[2j + 1]) and s[j] = (sin_nu[2j], sin_nu[2j + 1]): the same products
// and sums in the same order, so the same bits; the yaw and roll sums are finished on two lanes
// (lane 0 yaw, lane 1 roll: each lane a0 + (S_odd + S_even), as evaluateOne's scalars).
LFE_HOT_INLINE void evaluateOneFull(const DatumSet& set, const Lanes* c, const Lanes* s,
                                    double out_rad[kAxisCount]) {
  const AxisCoefficients& y = set.axis[0];
  const AxisCoefficients& r = set.axis[1];
  const AxisCoefficients& p = set.axis[2];
  Lanes acc_y = {0.0, 0.0}, acc_r = {0.0, 0.0}, acc_p = {0.0, 0.0};
LFE_UNROLL(4)
  for (int j = 0; j < kMaxHarmonics / 2; ++j) {
    const int n = 2 * j;
    acc_y += load2(&y.a_arcsec[n]) * c[j] + load2(&y.b_arcsec[n]) * s[j];
    acc_r += load2(&r.a_arcsec[n]) * c[j] + load2(&r.b_arcsec[n]) * s[j];
    acc_p += load2(&p.a_arcsec[n]) * c[j] + load2(&p.b_arcsec[n]) * s[j];
  }
  const Lanes odd = {acc_y[0], acc_r[0]}, even = {acc_y[1], acc_r[1]};
  const Lanes a0 = {wide(y.a0_arcsec), wide(r.a0_arcsec)};
  const Lanes k = {kRadPerArcsec, kRadPerArcsec};
  const Lanes yr = (a0 + (odd + even)) * k;
  out_rad[0] = yr[0];
  out_rad[1] = yr[1];
  out_rad[2] = (wide(p.a0_arcsec) + (acc_p[0] + acc_p[1])) * kRadPerArcsec;
}

}  // namespace

void evaluateSetsFromPhasor(double c1, double s1, int m, const DatumSet* const* sets, int count,
                            double (*angles_rad)[kAxisCount]) {
  if (clampHarmonics(m) == kMaxHarmonics && count >= 0 && count <= kMaxSetsPerCycle) {
    // The flight tables' M: harmonicsFromPhasor's recurrence, its (cos nu, sin nu) vectors
    // regrouped into the pairs the sums load, without a pass through a Harmonics array.
    typedef double Pair2 __attribute__((vector_size(16)));
    const Pair2 rot_c = {c1, c1};
    const Pair2 rot_s = {-s1, s1};
    Pair2 z[kMaxHarmonics];
    z[0] = Pair2{c1, s1};
LFE_UNROLL(8)
    for (int n = 1; n < kMaxHarmonics; ++n) {
      const Pair2 swapped = {z[n - 1][1], z[n - 1][0]};
      z[n] = z[n - 1] * rot_c + swapped * rot_s;
    }
    Lanes c[kMaxHarmonics / 2], s[kMaxHarmonics / 2];
LFE_UNROLL(4)
    for (int j = 0; j < kMaxHarmonics / 2; ++j) {
      c[j] = Lanes{z[2 * j][0], z[2 * j + 1][0]};
      s[j] = Lanes{z[2 * j][1], z[2 * j + 1][1]};
    }
    for (int k = 0; k < count; ++k) {
      evaluateOneFull(*sets[k], c, s, angles_rad[k]);
    }
    return;
  }
  Harmonics h;  // local, not handed out: the compiler keeps what it can in registers
  harmonicsFromPhasor(c1, s1, m, h);
  evaluateAll(sets, count, h, angles_rad);
}

}  // namespace lfe

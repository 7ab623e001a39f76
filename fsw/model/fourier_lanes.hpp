// The model's binary32 lane kernel (docs/design/model.md, MDL-004), inline: the cycle
// (compensator.cpp) evaluates its sets through evaluateSetsHot below without a call, and
// fourier.cpp builds evaluateSets and evaluateSetsFromPhasor on the same functions, so that there
// is one implementation of the sums.
#pragma once

#include "common/hot.hpp"
#include "model/fourier.hpp"

namespace lfe {
namespace model_detail {

// The sums run in binary32, four lanes at a time (GCC vectors, vector_size(16): four floats).
// Vector extensions are lane-wise IEEE arithmetic: SSE on x86-64; on the Cortex-M7 (FPv5, no SIMD)
// and the PowerPC 750 the compiler splits them into the FPU's scalar single-precision operations,
// each lane the same operation in the same order, so every target rounds identically; -ffp-contract=off keeps them
// unfused. Lane l (0..3) of an axis holds harmonics n = l + 1 and l + 5 (index l and l + 4):
//   lane_l = ((a[l] c[l] + a[l+4] c[l+4]) + b[l] s[l]) + b[l+4] s[l+4]
// with c[i] = cos((i+1) u), s[i] = sin((i+1) u) rounded once from the double recurrence to
// binary32, and the axis sum is (lane_0 + lane_2) + (lane_1 + lane_3) in binary32, widened to
// double (exact), a0 added in double and converted by one double multiplication (MDL-004).
// Harmonics above M are 0 and their coefficients are not read (zero-filled copies below M = 8).
typedef float F4 __attribute__((vector_size(16)));
typedef double D2 __attribute__((vector_size(16)));
typedef int I4 __attribute__((vector_size(16)));

__attribute__((always_inline)) inline F4 load4(const Coefficient* p) {
  F4 v;
  __builtin_memcpy(&v, p, sizeof v);  // unaligned load of p[0..3]
  return v;
}

// The cycle's harmonics as binary32 lanes: c[0] = cos(n u) for n = 1..4, c[1] for n = 5..8; s alike.
struct Lanes4 {
  F4 c[2];
  F4 s[2];
};

__attribute__((always_inline)) inline double wide(Coefficient c) { return static_cast<double>(c); }

// One axis's four lane sums from four coefficient vectors (a[0..3], a[4..7], b[0..3], b[4..7]).
__attribute__((always_inline)) inline F4 axisLanes(F4 a_lo, F4 a_hi, F4 b_lo, F4 b_hi,
                                                   const Lanes4& h) {
  return ((a_lo * h.c[0] + a_hi * h.c[1]) + b_lo * h.s[0]) + b_hi * h.s[1];
}

// The three axes' lane sums reduced to (lane_0 + lane_2) + (lane_1 + lane_3) each, widened, a0
// added, converted to rad. Yaw and roll are reduced together on the lanes of one vector.
__attribute__((always_inline)) inline void finish(F4 y, F4 r, F4 p, const DatumSet& set,
                                                  double out_rad[kAxisCount]) {
  const F4 t0 = __builtin_shuffle(y, r, I4{0, 4, 1, 5});  // y0 r0 y1 r1
  const F4 t1 = __builtin_shuffle(y, r, I4{2, 6, 3, 7});  // y2 r2 y3 r3
  const F4 u = t0 + t1;                                   // y02 r02 y13 r13
  const F4 v = u + __builtin_shuffle(u, I4{2, 3, 0, 1});  // y02 + y13, r02 + r13, ..
  const F4 w = p + __builtin_shuffle(p, I4{2, 3, 0, 1});  // p02, p13, ..
  const float pz = w[0] + w[1];
  const D2 yr = {static_cast<double>(v[0]), static_cast<double>(v[1])};
  const D2 a0 = {wide(set.axis[0].a0_arcsec), wide(set.axis[1].a0_arcsec)};
  const D2 k = {kRadPerArcsec, kRadPerArcsec};
  const D2 out = (a0 + yr) * k;
  out_rad[0] = out[0];
  out_rad[1] = out[1];
  out_rad[2] = (wide(set.axis[2].a0_arcsec) + static_cast<double>(pz)) * kRadPerArcsec;
}

// A set with all eight harmonics (the flight tables' M): the coefficients straight from the table.
LFE_HOT_INLINE void evaluateFull(const DatumSet& set, const Lanes4& h, double out_rad[kAxisCount]) {
  const AxisCoefficients& y = set.axis[0];
  const AxisCoefficients& r = set.axis[1];
  const AxisCoefficients& p = set.axis[2];
  const F4 ly = axisLanes(load4(&y.a_arcsec[0]), load4(&y.a_arcsec[4]), load4(&y.b_arcsec[0]),
                          load4(&y.b_arcsec[4]), h);
  const F4 lr = axisLanes(load4(&r.a_arcsec[0]), load4(&r.a_arcsec[4]), load4(&r.b_arcsec[0]),
                          load4(&r.b_arcsec[4]), h);
  const F4 lp = axisLanes(load4(&p.a_arcsec[0]), load4(&p.a_arcsec[4]), load4(&p.b_arcsec[0]),
                          load4(&p.b_arcsec[4]), h);
  finish(ly, lr, lp, set, out_rad);
}

// The harmonics of the flight tables' M (8) from (cos u, sin u) as binary32 lanes: the recurrence
// of computeHarmonicsFromPhasor (the same operations, so the same bits, MDL-007), each
// (cos nu, sin nu) rounded once to binary32 and regrouped into the lanes the sums load.
LFE_HOT_INLINE void harmonicLanes8(double c1, double s1, Lanes4& lanes) {
    typedef double Pair2 __attribute__((vector_size(16)));
    typedef double D4 __attribute__((vector_size(32)));
    const Pair2 rot_c = {c1, c1};
    const Pair2 rot_s = {-s1, s1};
    Pair2 z[kMaxHarmonics];  // (cos nu, sin nu), n = 1..8
    z[0] = Pair2{c1, s1};
LFE_UNROLL(8)
    for (int n = 1; n < kMaxHarmonics; ++n) {
      const Pair2 swapped = {z[n - 1][1], z[n - 1][0]};
      z[n] = z[n - 1] * rot_c + swapped * rot_s;
    }
LFE_UNROLL(2)
    for (int g = 0; g < 2; ++g) {
      // c s c s of harmonics 4g + 1, 4g + 2 and of 4g + 3, 4g + 4, each rounded once to binary32.
      const F4 lo = __builtin_convertvector((D4{z[4 * g][0], z[4 * g][1], z[4 * g + 1][0], z[4 * g + 1][1]}), F4);
      const F4 hi = __builtin_convertvector((D4{z[4 * g + 2][0], z[4 * g + 2][1], z[4 * g + 3][0], z[4 * g + 3][1]}), F4);
      lanes.c[g] = __builtin_shuffle(lo, hi, I4{0, 2, 4, 6});
      lanes.s[g] = __builtin_shuffle(lo, hi, I4{1, 3, 5, 7});
    }
}

// Harmonics from (c1, s1) = (cos u, sin u) up to m, then every set's angles (MDL-007): inline for
// the flight tables' M = 8; any other m (clamped there) through fourier.cpp's two steps. count
// outside 0..kMaxSetsPerCycle: nothing is evaluated.
void evaluateSetsFromPhasorAnyM(double c1, double s1, int m, const DatumSet* const* sets,
                                int count, double (*angles_rad)[kAxisCount]);

LFE_HOT_INLINE void evaluateSetsHot(double c1, double s1, int m, const DatumSet* const* sets,
                                    int count, double (*angles_rad)[kAxisCount]) {
  if (m != kMaxHarmonics || count < 0 || count > kMaxSetsPerCycle) {
    evaluateSetsFromPhasorAnyM(c1, s1, m, sets, count, angles_rad);
    return;
  }
  Lanes4 lanes;
  harmonicLanes8(c1, s1, lanes);
  for (int k = 0; k < count; ++k) {
    evaluateFull(*sets[k], lanes, angles_rad[k]);
  }
}

}  // namespace model_detail
}  // namespace lfe

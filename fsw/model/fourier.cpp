// Fourier model evaluation (docs/design/model.md). Plain loops over fixed arrays: the model is
// evaluated for up to four datum sets per cycle, so it is kept free of Eigen and of branches
// inside the sums.
#include "model/fourier.hpp"

#include "math/trig.hpp"

#include "common/portability.hpp"  // last: poisons libm transcendentals and the heap

namespace lfe {
namespace {

int clampHarmonics(int m) {
  if (m < 0) {
    return 0;
  }
  return m > kMaxHarmonics ? kMaxHarmonics : m;
}

// The angle-addition recurrence: put(n, cos((n+1)u), sin((n+1)u)) for n = 0..m-1 from harmonic 1
// (c1, s1), the same values bit for bit for every caller. e^{i(n+1)u} = e^{inu} e^{iu} is a
// rotation by u per step: each step adds at most a few ulp and does not amplify earlier errors
// (|e^{iu}| = 1), so the error grows linearly in n. The Chebyshev form cos((n+1)u) =
// 2 cos u cos nu - cos((n-1)u) is cheaper but carries a rounding from step j into step n with the
// factor sin((n-j)u)/sin(u), up to n - j, so its error grows as n^2: not used.
template <typename Put>
void harmonicRecurrence(double c1, double s1, int m, Put put) {
  if (m <= 0) {
    return;
  }
  double c = c1;
  double s = s1;
  put(0, c, s);
  for (int n = 1; n < m; ++n) {
    const double cn = c * c1 - s * s1;
    const double sn = s * c1 + c * s1;
    c = cn;
    s = sn;
    put(n, c, s);
  }
}

// One set's three angles: per axis the sum over the harmonics n = 1..m in binary32, harmonic by
// harmonic from +0: sum = sum + (a_n cos(n u) + b_n sin(n u)) (MDL-004), then widened (exact), a0
// added in double, one conversion to rad (MDL-003). c, s: the harmonics in binary32. The three
// axes share one pass over the harmonics.
inline void evaluateSet(const DatumSet& set, const float* c, const float* s, int m,
                        double angles_rad[kAxisCount]) {
  const AxisCoefficients& yaw = set.axis[0];
  const AxisCoefficients& roll = set.axis[1];
  const AxisCoefficients& pitch = set.axis[2];
  float sum_yaw = 0.0f;
  float sum_roll = 0.0f;
  float sum_pitch = 0.0f;
  for (int n = 0; n < m; ++n) {
    sum_yaw += yaw.a_arcsec[n] * c[n] + yaw.b_arcsec[n] * s[n];
    sum_roll += roll.a_arcsec[n] * c[n] + roll.b_arcsec[n] * s[n];
    sum_pitch += pitch.a_arcsec[n] * c[n] + pitch.b_arcsec[n] * s[n];
  }
  angles_rad[0] = (static_cast<double>(yaw.a0_arcsec) + static_cast<double>(sum_yaw)) * kRadPerArcsec;
  angles_rad[1] = (static_cast<double>(roll.a0_arcsec) + static_cast<double>(sum_roll)) * kRadPerArcsec;
  angles_rad[2] = (static_cast<double>(pitch.a0_arcsec) + static_cast<double>(sum_pitch)) * kRadPerArcsec;
}

// Every set from the m (0..kMaxHarmonics) binary32 harmonics c, s; entries from m on are not read.
void evaluateRounded(const DatumSet* const* sets, int count, const float* c, const float* s, int m,
                     double (*angles_rad)[kAxisCount]) {
  for (int k = 0; k < count; ++k) {
    // The same function either way; for the flight tables' M (all eight harmonics) with a
    // constant bound, so that the compiler may unroll the sums. The operations and their order
    // are the same.
    if (m == kMaxHarmonics) {
      evaluateSet(*sets[k], c, s, kMaxHarmonics, angles_rad[k]);
    } else {
      evaluateSet(*sets[k], c, s, m, angles_rad[k]);
    }
  }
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

void computeHarmonicsFromPhasor(double c1, double s1, int m, Harmonics& h) {
  h.m = clampHarmonics(m);
  for (int n = h.m; n < kMaxHarmonics; ++n) {
    h.cos_nu[n] = 0.0;
    h.sin_nu[n] = 0.0;
  }
  harmonicRecurrence(c1, s1, h.m, [&h](int n, double c, double s) {
    h.cos_nu[n] = c;
    h.sin_nu[n] = s;
  });
}

void evaluateSets(const DatumSet* const* sets, int count, const Harmonics& h,
                  double (*angles_rad)[kAxisCount]) {
  if (count < 0 || count > kMaxSetsPerCycle) {
    return;  // more than a cycle can need: nothing is evaluated
  }
  const int m = clampHarmonics(h.m);
  // The harmonics rounded once to the coefficients' binary32 (MDL-004).
  float c[kMaxHarmonics];
  float s[kMaxHarmonics];
  for (int n = 0; n < m; ++n) {
    c[n] = static_cast<float>(h.cos_nu[n]);
    s[n] = static_cast<float>(h.sin_nu[n]);
  }
  evaluateRounded(sets, count, c, s, m, angles_rad);
}

// The cycle's call: the recurrence's values rounded to binary32 as they are made (the same bits
// as computeHarmonicsFromPhasor then evaluateSets, without the double array in between).
void evaluateSetsFromPhasor(double c1, double s1, int m, const DatumSet* const* sets, int count,
                            double (*angles_rad)[kAxisCount]) {
  if (count < 0 || count > kMaxSetsPerCycle) {
    return;
  }
  const int mm = clampHarmonics(m);
  float c[kMaxHarmonics];
  float s[kMaxHarmonics];
  harmonicRecurrence(c1, s1, mm, [&c, &s](int n, double cn, double sn) {
    c[n] = static_cast<float>(cn);
    s[n] = static_cast<float>(sn);
  });
  evaluateRounded(sets, count, c, s, mm, angles_rad);
}

}  // namespace lfe

// Own sine/cosine and atan2 kernels (docs/design/math.md). Every coefficient was fitted by the
// Remez script in that note (weighted minimax, mpmath at 256 bits) and rounded to double; the
// constants are written with 17 significant digits (trailing zeros dropped), which names one
// double exactly.
#include "math/trig.hpp"

#include <cmath>
#include <limits>

#include "common/portability.hpp"

namespace lfe {
namespace math {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Below 2^-26, sin x = x is the correctly rounded result (x^2/6 < 2^-54.5), and returning x keeps
// the sign of -0 (the polynomial path would turn -0 into +0); cos x = 1 - x^2/2 in one rounding
// is correctly rounded there (1 up to 2^-26.5, 1 - 2^-53 above).
constexpr double kTinyArg_rad = 1.4901161193847656e-08;  // 2^-26

// ---- Argument reduction x = k pi/2 + r (Cody-Waite) --------------------------------------------
constexpr double kTwoOverPi = 0.63661977236758138;
// 1.5 * 2^52: (v + shift) - shift rounds |v| < 2^51 to the nearest integer with plain IEEE adds.
constexpr double kRoundShift = 6755399441055744.0;
// pi/2 = part1 + part2 + part3 + O(2^-130). Part 1 carries 37 significant bits and part 2 ends at
// bit 2^-74, so k * part1 and k * part2 are exact for |k| < 2^16 (|x| <= 1e5 gives |k| <= 63662).
// The closest double to a multiple of pi/2 below 1e5 is 45.553093477052 (r = 2^-60.5); the
// reduction error there is below 2^-117.
constexpr double kPio2Part1 = 1.5707963267923333;
constexpr double kPio2Part2 = 2.5633441515839558e-12;
constexpr double kPio2Part3 = 1.0562999066987428e-23;

// ---- Kernels on |r| <= 0.7854 (pi/4 plus margin for the rounded k), z = r^2 --------------------
// sin r = r + r^3 S(z); relative error of the fit 2^-56.3 after rounding the coefficients.
constexpr double kS0 = -0.1666666666666663;
constexpr double kS1 = 0.0083333333333221182;
constexpr double kS2 = -0.00019841269829589325;
constexpr double kS3 = 2.7557313621308956e-06;
constexpr double kS4 = -2.5050747750415366e-08;
constexpr double kS5 = 1.5896229413316892e-10;
// cos r = 1 - z/2 + z^2 C(z); relative error of the fit 2^-59.7.
constexpr double kC0 = 0.041666666666666595;
constexpr double kC1 = -0.0013888888888873056;
constexpr double kC2 = 2.480158728885148e-05;
constexpr double kC3 = -2.7557314179230132e-07;
constexpr double kC4 = 2.0875700832666822e-09;
constexpr double kC5 = -1.1358536026755231e-11;

// ---- Small-angle kernel (|x| <= 0.02): plain Taylor terms ---------------------------------------
// Truncation: sin after x^7, relative x^8/9! < 7e-20; cos after x^8, x^10/10! < 3e-24.

// ---- atan ---------------------------------------------------------------------------------------
// atan d = d + d^3 A(z), |d| <= 0.0938, z = d^2; relative error of the fit 2^-63.0.
constexpr double kA0 = -0.33333333333333309;
constexpr double kA1 = 0.19999999999944928;
constexpr double kA2 = -0.14285714245146724;
constexpr double kA3 = 0.11111097365446279;
constexpr double kA4 = -0.090885518800152471;
constexpr double kA5 = 0.074929189539735014;
// Below 3/32 the polynomial is used directly (j = 0). With j = 1 from 1/16 on, the sum
// atan(1/8) + d would cancel (d down to -atan t), and d's rounding would cost up to 1 ulp more.
constexpr double kAtanDirectMax = 0.09375;
// Quadrant offsets as hi + lo, indexed by octant = 2 * (x < 0) + (|y| > |x|):
// result = hi + lo + sign * atan(min/max).
constexpr double kOffsetHi_rad[4] = {0.0, 1.5707963267948966, 3.1415926535897931,
                                     1.5707963267948966};
constexpr double kOffsetLo_rad[4] = {0.0, 6.123233995736766e-17, 1.2246467991473532e-16,
                                     6.123233995736766e-17};
constexpr double kOffsetSign[4] = {1.0, -1.0, -1.0, 1.0};
constexpr double kQuarterPi = 0.78539816339744828;
constexpr double kThreeQuarterPi = 2.3561944901923448;

struct Reduced {
  double hi;      // r = hi + lo, |hi| <= pi/4 (+ rounding of k), |lo| <= ulp(hi)/2
  double lo;
  int quadrant;   // k mod 4
};

// x = k pi/2 + hi + lo for kTinyArg_rad <= |x| <= kTrigMaxArg_rad.
inline Reduced reduceHalfPi(double x_rad) {
  const double k = (x_rad * kTwoOverPi + kRoundShift) - kRoundShift;
  const double t = x_rad - k * kPio2Part1;  // exact: k*part1 exact, and within a factor 2 of x
  const double w = k * kPio2Part2;          // exact
  const double u = t - w;
  // t - w == u + (t - u) - w exactly: if |t| >= |w| this is Fast2Sum; otherwise |u| < 2|w| < 2^-21
  // and u lies on the 2^-74 grid of t and w, so u is exact and the correction is 0.
  const double tail = ((t - u) - w) - k * kPio2Part3;
  Reduced r;
  r.hi = u + tail;
  r.lo = (u - r.hi) + tail;  // |u| >> |tail|: the error of the last add, exactly
  r.quadrant = static_cast<int>(k) & 3;  // two's complement: k mod 4 also for k < 0
  return r;
}

// sin(hi + lo) = hi + hi^3 S(z) + lo (1 - z/2) + O(lo^2).
inline double sinKernel(double hi, double lo, double z) {
  const double p = kS0 + z * (kS1 + z * (kS2 + z * (kS3 + z * (kS4 + z * kS5))));
  return hi + (lo + z * (hi * p - 0.5 * lo));
}

// cos(hi + lo) = 1 - z/2 + z^2 C(z) - hi lo. The rounding error of 1 - z/2 is recovered exactly
// ((1 - w) - z/2, valid since 1 >= z/2) and added back: it is the largest single error here.
inline double cosKernel(double hi, double lo, double z) {
  const double q = kC0 + z * (kC1 + z * (kC2 + z * (kC3 + z * (kC4 + z * kC5))));
  const double half_z = 0.5 * z;
  const double w = 1.0 - half_z;
  return w + (((1.0 - w) - half_z) + (z * z * q - hi * lo));
}

// Tiny, too large, infinite or NaN arguments (MATH-003).
void sinCosOutside(double x_rad, double& s, double& c) {
  if (std::fabs(x_rad) < kTinyArg_rad) {  // includes +-0
    s = x_rad;
    // 1 - x^2/2 in one rounding: 1 for |x| < 2^-27, 1 - 2^-53 (correctly rounded) up to 2^-26.
    c = 1.0 - 0.5 * (x_rad * x_rad);
    return;
  }
  s = kNaN;
  c = kNaN;
}

// atan t for 0 <= t <= 1 as hi + lo (|lo| <= ulp(hi)): atan t = atan(j/8) + atan d with
// d = (t - j/8) / (1 + t j/8); j = 0 below 3/32, else the nearest eighth, so |d| <= 3/32 and
// |d| <= atan(t)/3 where j > 0. The rounding of the denominator is recovered and removed
// (d = q - q e), and the sum atan(j/8) + d is kept as hi + lo.
struct Atan {
  double hi;
  double lo;
};
inline Atan atanUnit(double t) {
  // t * 8 is in [0.75, 8] here: for x >= 0.5 the sum x + 0.5 is exact in binary64, so the
  // truncation is round-half-up (a tie takes the upper eighth; |d| <= 1/16 either way).
  // NOLINTNEXTLINE(bugprone-incorrect-roundings): exact for t * 8 >= 0.5 (above); lround is libm
  const int j = t < kAtanDirectMax ? 0 : static_cast<int>(t * 8.0 + 0.5);  // 0..8
  const double c = 0.125 * static_cast<double>(j);
  const double tc = t * c;
  const double den = 1.0 + tc;
  const double den_err = (1.0 - den) + tc;  // 1 + tc == den + den_err exactly, as 1 >= tc
  const double q = (t - c) / den;           // t - c is exact (Sterbenz)
  const double d = q - q * den_err;         // 1/(den + e) = (1/den)(1 - e/den), den in [1, 2]
  const double z = d * d;
  const double p = kA0 + z * (kA1 + z * (kA2 + z * (kA3 + z * (kA4 + z * kA5))));
  const double base = detail::kAtanEighthsHi_rad[j];
  Atan a;
  a.hi = base + d;  // Fast2Sum below: |base| >= |d|, or base = 0
  a.lo = ((base - a.hi) + d) + (detail::kAtanEighthsLo_rad[j] + d * z * p);
  return a;
}

// NaN in either argument, (0, 0) and (inf, inf): the cases where min/max is 0/0 or inf/inf.
double arcTan2Special(double y, double x) {
  if (std::isnan(x) || std::isnan(y)) {
    return x + y;
  }
  if (y == 0.0) {  // both zero
    return y;
  }
  return std::copysign(x > 0.0 ? kQuarterPi : kThreeQuarterPi, y);  // both infinite
}

}  // namespace

void sinCos(double x_rad, double& s, double& c) {
  const double ax = std::fabs(x_rad);
  if (!(ax >= kTinyArg_rad && ax <= kTrigMaxArg_rad)) {  // also true for NaN
    sinCosOutside(x_rad, s, c);
    return;
  }
  const Reduced r = reduceHalfPi(x_rad);
  const double z = r.hi * r.hi;
  const double sin_r = sinKernel(r.hi, r.lo, z);
  const double cos_r = cosKernel(r.hi, r.lo, z);
  // sin(r + k pi/2), cos(r + k pi/2) for k mod 4 = 0, 1, 2, 3: (s, c), (c, -s), (-s, -c), (-c, s).
  const bool odd = (r.quadrant & 1) != 0;
  const double a = odd ? cos_r : sin_r;
  const double b = odd ? sin_r : cos_r;
  s = (r.quadrant & 2) != 0 ? -a : a;
  c = ((r.quadrant + 1) & 2) != 0 ? -b : b;
}

double sine(double x_rad) {
  double s = 0.0;
  double c = 0.0;
  sinCos(x_rad, s, c);
  return s;
}

double cosine(double x_rad) {
  double s = 0.0;
  double c = 0.0;
  sinCos(x_rad, s, c);
  return c;
}

double arcTan2(double y, double x) {
  const double ax = std::fabs(x);
  const double ay = std::fabs(y);
  const bool steep = ay > ax;  // false when either is NaN
  const double t = (steep ? ax : ay) / (steep ? ay : ax);  // in [0, 1], or NaN (see Special)
  if (!(t <= 1.0)) {
    return arcTan2Special(y, x);
  }
  const Atan a = atanUnit(t);
  const int octant = (x < 0.0 ? 2 : 0) + (steep ? 1 : 0);
  const double offset = kOffsetHi_rad[octant];
  const double sign = kOffsetSign[octant];
  // offset + sign * (a.hi + a.lo) with one rounding at the end: |offset| >= |a.hi| or offset = 0.
  const double v = offset + sign * a.hi;
  const double v_err = (offset - v) + sign * a.hi;
  const double r = v + (v_err + (kOffsetLo_rad[octant] + sign * a.lo));
  return std::copysign(r, y);
}

}  // namespace math
}  // namespace lfe

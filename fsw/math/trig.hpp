// On-board trigonometry: sine/cosine and atan2 from our own polynomial kernels, so that every
// target computes the same bits (libm differs between glibc, newlib and vendor libraries).
// Requirement IDs and measured errors: docs/design/math.md (MATH-xxx).
#pragma once

namespace lfe {
namespace math {

constexpr double kPi = 3.1415926535897931;       // double nearest pi
constexpr double kHalfPi = 1.5707963267948966;   // double nearest pi/2
constexpr double kTwoPi = 6.2831853071795862;    // double nearest 2 pi

// sinCos, sine and cosine meet their error bound (<= 1 ulp, MATH-002) for |x| <= this. Beyond it,
// and for NaN or infinity, both results are NaN (MATH-003): on-board phases are wrapped to
// [0, 2 pi) first, so a larger argument means an upstream fault that must not pass silently.
constexpr double kTrigMaxArg_rad = 1.0e5;

// Range of the fast kernel sinCosSmall (MATH-004). Datum corrections are bounded to 1 degree
// (table.hpp kMaxAxisSumArcsec), so their half-angles stay below 0.0088 rad.
constexpr double kSmallAngleMax_rad = 0.02;

// s = sin(x), c = cos(x), one argument reduction for both.
void sinCos(double x_rad, double& s, double& c);
double sine(double x_rad);
double cosine(double x_rad);

// s = sin(x), c = cos(x) for |x| <= kSmallAngleMax_rad by a short Taylor kernel (no argument
// reduction); any other x (including NaN) falls back to sinCos, so the result is always defined.
// Inline: it runs for every datum angle of every cycle. For |x| < 2^-26 the result is
// (x, 1 - x^2/2 rounded once),
// exactly as sinCos gives (signed zero included).
inline void sinCosSmall(double x_rad, double& s, double& c) {
  const double ax = x_rad < 0.0 ? -x_rad : x_rad;
  if (!(ax <= kSmallAngleMax_rad)) {  // large, or NaN
    sinCos(x_rad, s, c);
    return;
  }
  if (ax < 1.4901161193847656e-08) {  // 2^-26: as sinCos (keeps sin(-0) = -0)
    s = x_rad;
    c = 1.0 - 0.5 * (x_rad * x_rad);  // correctly rounded: 1 - 2^-53 above 2^-26.5
    return;
  }
  // Taylor terms to x^7 / x^8: the first omitted term is below 2e-17 relative at 0.02 rad.
  const double z = x_rad * x_rad;
  s = x_rad + x_rad * (z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0))));
  c = 1.0 + z * (-0.5 + z * (1.0 / 24.0 + z * (-1.0 / 720.0 + z * (1.0 / 40320.0))));
}

// atan2(y, x) in [-pi, pi], quadrants as C99 Annex F. Exceptions: (+-0, +-0) returns y (a signed
// zero: the direction is undefined, 0 is the value callers expect); NaN in gives NaN out.
double arcTan2(double y, double x);

// atan(t) for |t| <= kSmallAtanMax by its odd Taylor polynomial to t^9 (first omitted term below
// 1e-21 relative); any other t falls back to arcTan2(t, 1). Used where the result is a small
// difference of angles (the inter-boresight monitor), which is also better conditioned than
// subtracting two large angles.
constexpr double kSmallAtanMax = 0.01;
inline double arcTanSmall(double t) {
  const double at = t < 0.0 ? -t : t;
  if (!(at <= kSmallAtanMax)) {
    return arcTan2(t, 1.0);
  }
  const double z = t * t;
  return t + t * (z * (-1.0 / 3.0 + z * (1.0 / 5.0 + z * (-1.0 / 7.0 + z * (1.0 / 9.0)))));
}

namespace detail {
// atan(j/8), j = 0..8, as hi + lo (hi = double nearest, lo = remainder). Values from mpmath at
// 256 bits (docs/design/math.md); tests/fsw/math checks hi against libm atan and hi+lo against
// atanl. Exposed only so that the test can check them.
inline constexpr int kAtanTableSize = 9;
inline constexpr double kAtanEighthsHi_rad[kAtanTableSize] = {
    0.0,
    0.12435499454676144,
    0.24497866312686414,
    0.35877067027057225,
    0.46364760900080609,
    0.55859931534356244,
    0.64350110879328437,
    0.71882999962162453,
    0.78539816339744828,
};
inline constexpr double kAtanEighthsLo_rad[kAtanTableSize] = {
    0.0,
    -3.1253241424539383e-18,
    1.0698755618734451e-17,
    -2.4623815582638635e-17,
    2.2698777452961687e-17,
    -5.4556305485916264e-18,
    1.5834785051444286e-17,
    -2.1478388444456983e-17,
    3.061616997868383e-17,
};
}  // namespace detail

}  // namespace math
}  // namespace lfe

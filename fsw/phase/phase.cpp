// Phase computations (docs/design/phase.md). The wrap works on a double-double angle so that
// a phase of 1e5 rad (1e8 s of a LEO orbit) keeps every bit the inputs carry.
#include "phase/phase.hpp"

#include <cmath>
#include <limits>

#include "math/trig.hpp"

#include "common/portability.hpp"

namespace lfe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInvTwoPi = 0.15915494309189535;
// 2 pi = part1 + part2 + part3 + O(2^-107). Parts 1 and 2 carry 26 significant bits, so k * part
// is exact for |k| < 2^27 (|angle| <= 5e8 rad gives |k| <= 8e7).
constexpr double kTwoPiPart1 = 6.2831852436065674;
constexpr double kTwoPiPart2 = 6.3573018849183427e-08;
constexpr double kTwoPiPart3 = 2.4492935982947064e-16;

// Veltkamp's split: a == hi + lo with hi of 26 and lo of 26 significant bits (|a| < 2^995).
constexpr double kSplitter = 134217729.0;  // 2^27 + 1

struct Split {
  double hi;
  double lo;
};

Split split(double a) {
  const double scaled = kSplitter * a;
  Split s;
  s.hi = scaled - (scaled - a);
  s.lo = a - s.hi;
  return s;
}

// a * b == product + returned error exactly (Dekker's product; no FMA: -ffp-contract=off).
double productError(double a, double b, double product) {
  const Split as = split(a);
  const Split bs = split(b);
  return ((as.hi * bs.hi - product) + as.hi * bs.lo + as.lo * bs.hi) + as.lo * bs.lo;
}

// a + b == sum + returned error exactly (Knuth's TwoSum, any magnitudes).
double sumError(double a, double b, double sum) {
  const double b_virtual = sum - a;
  const double a_virtual = sum - b_virtual;
  return (a - a_virtual) + (b - b_virtual);
}

// (hi + lo) - k 2 pi with one rounding in the last add. hi - k part1 is exact (Sterbenz) for
// k >= 0 and k <= -2; for k = -1 it rounds once more, by at most 2^-51.
double reduce(double hi, double lo, double k) {
  return ((hi - k * kTwoPiPart1) - k * kTwoPiPart2) + (lo - k * kTwoPiPart3);
}

// (hi + lo) mod 2 pi in [0, kTwoPi), for |lo| <= ulp(hi).
double wrapSum(double hi, double lo) {
  if (!(std::fabs(hi) <= kMaxWrapAngle_rad)) {  // also NaN and infinity
    return kNaN;
  }
  // Fast paths for the common on-board case (a phase within one turn of [0, 2 pi)): the same
  // reduction with k = 0, -1 or +1 fixed, taken only when its remainder is in range, so the
  // result is bit-identical to the general path below.
  if (hi >= 0.0 && hi < math::kTwoPi && lo == 0.0) {
    return hi + 0.0;
  }
  if (hi >= -math::kTwoPi && hi < 2.0 * math::kTwoPi) {
    const double r1 = reduce(hi, lo, hi < 0.0 ? -1.0 : 1.0);
    if (r1 >= 0.0 && r1 < math::kTwoPi) {
      return r1 + 0.0;
    }
  }
  double k = std::floor(hi * kInvTwoPi);
  double r = reduce(hi, lo, k);
  // k is off by one when hi is within rounding of a multiple of 2 pi: retry once. A remainder that
  // still falls outside lies within 2^-51 of 2 pi, i.e. of 0 on the circle.
  if (r < 0.0) {
    k -= 1.0;
    r = reduce(hi, lo, k);
    return r >= math::kTwoPi ? 0.0 : r;
  }
  if (r >= math::kTwoPi) {
    k += 1.0;
    r = reduce(hi, lo, k);
    return r < 0.0 ? 0.0 : r + 0.0;
  }
  return r + 0.0;  // -0 -> +0
}

// Degeneracy limits of argumentOfLatitude (PHS-005).
constexpr double kMinRadius_m = 1.0;
constexpr double kMaxRadius_m = 1.0e9;
constexpr double kMinSinAngle = 1.0e-6;  // |h| vs |r||v_i|, and |node| vs |h| (sin inclination)
// The phasor's |(x, y)|^2 is formed from (x, y) scaled by an exact power of two when it would
// overflow (2^1000 and above) or be subnormal-close (below 2^-900), so that it keeps 53 bits.
constexpr double kPhasorScaleAbove = 0x1p1000;
constexpr double kPhasorScaleBelow = 0x1p-900;
constexpr double kPhasorScaleDown = 0x1p-600;
constexpr double kPhasorScaleUp = 0x1p600;

double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void cross3(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace

double wrapTwoPiGeneral(double angle_rad) { return wrapSum(angle_rad, 0.0); }

double timePhase(double t_s, double t0_s, double omega0_rad_s) {
  const double dt_s = t_s - t0_s;
  const double dt_err_s = sumError(t_s, -t0_s, dt_s);  // 0 whenever t and t0 are within 2x
  const double phase_rad = omega0_rad_s * dt_s;
  if (!(std::fabs(phase_rad) <= kMaxWrapAngle_rad)) {  // keeps the split below free of overflow
    return kNaN;
  }
  const double phase_err_rad =
      productError(omega0_rad_s, dt_s, phase_rad) + omega0_rad_s * dt_err_s;
  return wrapSum(phase_rad, phase_err_rad);
}

bool orbitPhaseOf(const double r_ecef_m[3], const double v_ecef_m_s[3], OrbitPhase& out) {
  out = OrbitPhase{0.0, 1.0, 0.0, 0.0};
  // Inertial-equivalent velocity v_i = v + omega_E x r, omega_E = (0, 0, w).
  const double v_i[3] = {v_ecef_m_s[0] - kEarthRate_rad_s * r_ecef_m[1],
                         v_ecef_m_s[1] + kEarthRate_rad_s * r_ecef_m[0], v_ecef_m_s[2]};
  double h[3];
  cross3(r_ecef_m, v_i, h);
  const double r2 = dot3(r_ecef_m, r_ecef_m);
  const double v2 = dot3(v_i, v_i);
  const double h2 = dot3(h, h);
  const double n2 = h[0] * h[0] + h[1] * h[1];  // node n = z x h = (-h_y, h_x, 0)
  const double inf = std::numeric_limits<double>::infinity();
  // Every comparison is false for NaN; h2 < inf also rejects an infinite v.
  const bool ok = r2 >= kMinRadius_m * kMinRadius_m && r2 <= kMaxRadius_m * kMaxRadius_m &&
                  h2 < inf && h2 > (kMinSinAngle * kMinSinAngle) * (r2 * v2) &&
                  n2 > (kMinSinAngle * kMinSinAngle) * h2;
  if (!ok) {
    return false;
  }
  const double h_norm = std::sqrt(h2);
  // u = atan2(r.(h x n)/|h|, r.n). With h x n = h x (z x h) = |h|^2 z - h_z h and r.h = 0, the
  // first argument is |h| r_z (dropping r.h, which is only rounding noise), so
  // u = atan2(|h| r_z, r.n) with r.n = r_y h_x - r_x h_y; both are |r||n| (sin u, cos u).
  double y = h_norm * r_ecef_m[2];
  double x = r_ecef_m[1] * h[0] - r_ecef_m[0] * h[1];
  out.u_rad = wrapTwoPi(math::arcTan2(y, x));
  out.u_rate_rad_s = h_norm / r2;
  // The phasor straight from the same two numbers: (cos u, sin u) = (x, y) / |(x, y)|. |(x, y)| is
  // |r| |n| > 0 (the checks above); a square that would overflow or lose bits to underflow is
  // avoided by an exact power-of-two scaling of both.
  double rho2 = x * x + y * y;
  if (!(rho2 < kPhasorScaleAbove)) {
    x *= kPhasorScaleDown, y *= kPhasorScaleDown;
    rho2 = x * x + y * y;
  } else if (rho2 < kPhasorScaleBelow) {
    x *= kPhasorScaleUp, y *= kPhasorScaleUp;
    rho2 = x * x + y * y;
  }
  const double inv_rho = 1.0 / std::sqrt(rho2);
  out.cos_u = x * inv_rho;
  out.sin_u = y * inv_rho;
  return true;
}

bool argumentOfLatitude(const double r_ecef_m[3], const double v_ecef_m_s[3], double& u_rad,
                        double& u_rate_rad_s) {
  OrbitPhase phase;
  const bool ok = orbitPhaseOf(r_ecef_m, v_ecef_m_s, phase);
  u_rad = phase.u_rad;
  u_rate_rad_s = phase.u_rate_rad_s;
  return ok;
}

}  // namespace lfe

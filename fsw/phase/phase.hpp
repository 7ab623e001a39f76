// Phase of the LFE model: Wang et al.'s time phase omega0 (t - t0), or the argument of latitude u of
// the GPS fix (docs/conventions.md "Model"). Requirement IDs: docs/design/phase.md (PHS-xxx).
#pragma once

#include "math/trig.hpp"

namespace lfe {

constexpr double kEarthRate_rad_s = 7.2921151467e-5;  // WGS84 Earth rotation rate about +z ECEF

// wrapTwoPi and timePhase meet their error bound for |angle| <= this (about 8e7 turns). Larger or
// non-finite angles give NaN: a phase that large is an upstream fault (PHS-002).
constexpr double kMaxWrapAngle_rad = 5.0e8;

// angle mod 2 pi in [0, kTwoPi) (math/trig.hpp), within 2 ulp of 2 pi (1.8e-15 rad) of the exact
// remainder (PHS-001).
// Inline: angles already in [0, kTwoPi) (the per-cycle case) return at once, as wrapSum's own
// first fast path does; everything else goes to the general reduction.
double wrapTwoPiGeneral(double angle_rad);
inline double wrapTwoPi(double angle_rad) {
  if (angle_rad >= 0.0 && angle_rad < math::kTwoPi) {
    return angle_rad + 0.0;  // -0 -> +0
  }
  return wrapTwoPiGeneral(angle_rad);
}

// omega0 (t - t0) mod 2 pi in [0, kTwoPi). The difference and the product are carried exactly
// (double-double), so the result is within 2 ulp of 2 pi of the exact value for the given doubles,
// for any |omega0 (t - t0)| <= kMaxWrapAngle_rad (|t - t0| <= 1e8 s at any LEO rate) (PHS-003).
double timePhase(double t_s, double t0_s, double omega0_rad_s);

// Argument of latitude u in [0, kTwoPi) and its rate |h| / |r|^2 [rad/s] from a GPS fix
// (WGS84/ITRF position, velocity relative to the rotating frame). Uses v + omega_E x r, so no
// Earth orientation model is needed (docs/design/phase.md). Returns false, with u = rate = 0, for
// non-finite input, |r| < 1 m or > 1e9 m, an angular momentum below 1e-6 |r| |v_i| (radial
// motion), or a node vector below 1e-6 |h| (inclination within 1e-6 rad of 0 or pi: the node is
// undefined) (PHS-004, PHS-005).
bool argumentOfLatitude(const double r_ecef_m[3], const double v_ecef_m_s[3], double& u_rad,
                        double& u_rate_rad_s);

// (u + rate dt) wrapped to [0, kTwoPi): the phase between GPS fixes (PHS-006).
inline double propagatePhase(double u_rad, double u_rate_rad_s, double dt_s) {
  return wrapTwoPi(u_rad + u_rate_rad_s * dt_s);
}

// The phase of a GPS fix with its phasor, for the model's harmonics without a per-cycle sinCos.
struct OrbitPhase {
  double u_rad;         // [rad] argument of latitude in [0, kTwoPi), as argumentOfLatitude
  double cos_u;         // [-] cos u, from the ECEF geometry directly (PHS-008)
  double sin_u;         // [-] sin u
  double u_rate_rad_s;  // [rad/s] |h| / |r|^2
};

// argumentOfLatitude's u and rate (bit for bit) and (cos u, sin u) = (x, y) / |(x, y)| from the
// same two arguments x = r.n, y = |h| r_z that atan2 receives: within 1e-15 of the exact cos u,
// sin u for a circular orbit (PHS-008). False (u = 0, phasor (1, 0), rate 0) as argumentOfLatitude.
bool orbitPhaseOf(const double r_ecef_m[3], const double v_ecef_m_s[3], OrbitPhase& out);

// The fix's phasor turned by the angle propagatePhase adds, rate * dt (one small rotation,
// sinCosSmall of the angle; sinCos beyond 0.02 rad): (cos, sin) of the phase at t_fix + dt within
// 1e-15 for |rate dt| up to the 60 s a fix is used (PHS-009).
// Inline: it runs every cycle.
inline void propagatePhasor(const OrbitPhase& fix, double dt_s, double& cos_u, double& sin_u) {
  double s = 0.0;
  double c = 0.0;
  math::sinCosSmall(fix.u_rate_rad_s * dt_s, s, c);  // the angle propagatePhase adds
  cos_u = fix.cos_u * c - fix.sin_u * s;
  sin_u = fix.sin_u * c + fix.cos_u * s;
}

}  // namespace lfe

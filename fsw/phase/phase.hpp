// Phase of the LFE model: the seed's time phase omega0 (t - t0), or the argument of latitude u of
// the GPS fix (BRIEF "Phase"). Requirement IDs: docs/design/phase.md (PHS-xxx).
#pragma once

namespace lfe {

constexpr double kEarthRate_rad_s = 7.2921151467e-5;  // WGS84 Earth rotation rate about +z ECEF

// wrapTwoPi and timePhase meet their error bound for |angle| <= this (about 8e7 turns). Larger or
// non-finite angles give NaN: a phase that large is an upstream fault (PHS-002).
constexpr double kMaxWrapAngle_rad = 5.0e8;

// angle mod 2 pi in [0, kTwoPi) (math/trig.hpp), within 2 ulp of 2 pi (1.8e-15 rad) of the exact
// remainder (PHS-001).
double wrapTwoPi(double angle_rad);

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
double propagatePhase(double u_rad, double u_rate_rad_s, double dt_s);

}  // namespace lfe

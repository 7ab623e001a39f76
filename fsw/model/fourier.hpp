// The LFE Fourier model of one datum set (Wang et al. eq. 1 plus a constant term a0, docs/conventions.md "Model"):
//   angle(u) = a0 + sum_{n=1..M} (a_n cos(n u) + b_n sin(n u))   per axis (yaw, roll, pitch).
// The harmonics cos(n u), sin(n u) are computed once per cycle (one sinCos) and shared by every
// datum set evaluated in that cycle. Requirement IDs: docs/design/model.md (MDL-xxx).
#pragma once

#include "table/table.hpp"

namespace lfe {

// [rad/arcsec] pi / 648000 (1 arcsec = pi / (180 * 3600) rad), double nearest.
constexpr double kRadPerArcsec = 4.8481368110953598e-06;

// cos_nu[n-1] = cos(n u), sin_nu[n-1] = sin(n u) for n = 1..m; entries from m on are 0.
struct Harmonics {
  int m;  // number of harmonics computed, 0..kMaxHarmonics
  double cos_nu[kMaxHarmonics];
  double sin_nu[kMaxHarmonics];
};

// The most datum sets one cycle evaluates: two pair sets + the ABC residual + the external set.
constexpr int kMaxSetsPerCycle = 4;

// Harmonics of the phase u for n = 1..m (m clamped to 0..kMaxHarmonics): one sinCos, then the
// angle-addition recurrence (MDL-001, MDL-002). u outside the sinCos range gives NaN harmonics.
void computeHarmonics(double u_rad, int m, Harmonics& h);

// The same from harmonic 1 given as (c1, s1) = (cos u, sin u), e.g. the GPS phase's phasor
// (phase.hpp propagatePhasor): cos_nu[0] = c1, sin_nu[0] = s1 bit for bit, then the same
// recurrence; computeHarmonics(u) is sinCos(u) followed by this (MDL-006).
void computeHarmonicsFromPhasor(double c1, double s1, int m, Harmonics& h);

// angles_rad[k][axis] = (a0 + sum_{n=1..h.m} a_n cos(n u) + b_n sin(n u)) * kRadPerArcsec for each
// of the count (<= kMaxSetsPerCycle) sets, straight from the table's storage (arcsec binary32, the
// wire unit and type, so that a table dump re-encodes bit for bit). One pass over the harmonics
// serves every set. The sum over the harmonics runs in binary32, harmonic by harmonic (the
// harmonics rounded once to binary32), then is widened, a0 added in double and the angle
// converted by one multiplication (MDL-003, MDL-004: within (M + 2) x 2^-24 of the sum of
// |coefficients|; docs/design/model.md). Coefficients above h.m are not read.
void evaluateSets(const DatumSet* const* sets, int count, const Harmonics& h,
                  double (*angles_rad)[kAxisCount]);

// computeHarmonicsFromPhasor(c1, s1, m, h) followed by evaluateSets(sets, count, h, angles_rad),
// bit for bit, in one call (the cycle's entry point: the harmonics stay local) (MDL-007).
void evaluateSetsFromPhasor(double c1, double s1, int m, const DatumSet* const* sets, int count,
                            double (*angles_rad)[kAxisCount]);

}  // namespace lfe

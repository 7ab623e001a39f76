// The LFE Fourier model of one datum set (seed eq. 1 plus a constant term a0, BRIEF "Model"):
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

// One datum set in radians, ready to evaluate. Index [axis][n-1] as the table (axis 0 yaw,
// 1 roll, 2 pitch); harmonics from m on are 0.
struct FourierModel {
  int m;  // 0..kMaxHarmonics
  double a0_rad[kAxisCount];
  double a_rad[kAxisCount][kMaxHarmonics];
  double b_rad[kAxisCount][kMaxHarmonics];
};

// Harmonics of the phase u for n = 1..m (m clamped to 0..kMaxHarmonics): one sinCos, then the
// angle-addition recurrence (MDL-001, MDL-002). u outside the sinCos range gives NaN harmonics.
void computeHarmonics(double u_rad, int m, Harmonics& h);

// Copy a table's datum set, arcsec -> rad, keeping harmonics 1..m (m clamped to 0..kMaxHarmonics)
// and zeroing the rest (MDL-003).
void loadModel(const DatumSet& set, int m, FourierModel& out);

// angles_rad[axis] = a0 + sum_{n=1..M} a_n cos(n u) + b_n sin(n u), M = min(model.m, h.m): compute
// the harmonics for the table's M (one M per table). Summed in the order n = 1..M (MDL-004).
void evaluateModel(const FourierModel& model, const Harmonics& h, double angles_rad[kAxisCount]);

}  // namespace lfe

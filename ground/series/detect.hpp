// LFE detection (Wang et al. Figs 1-3): the inter-boresight angle of each pair AB, AC, BC minus its
// nominal value over time, from recorded telemetry, with fsw's own pair code (ground_series).
// Requirement IDs: docs/design/ground-fit.md (DET-xxx); CSV format: docs/icd/ground-products.md.
#pragma once

#include <string>
#include <vector>

#include "series/ground_series.hpp"

namespace lfe::sim {

struct DetectOptions {
  GroundSeriesOptions series;
  std::string out_dir;  // detect.csv, detect.png (created if missing)
  bool plots = true;
};

struct PairVariation {
  uint64_t samples = 0;
  double min_arcsec = 0.0, max_arcsec = 0.0, mean_arcsec = 0.0;
  double period_orbits = 0.0;     // dominant period (0: not estimated, under two orbits of data)
  double amplitude_arcsec = 0.0;  // amplitude of the sinusoid at that period
};

struct DetectResult {
  GroundSeriesSummary series;
  PairVariation pair[kPairCount];
  double orbit_period_s = 0.0;    // 2 pi / mean u rate of the GPS fixes (0: no fix)
  std::string csv_path;
  std::string plot_path;          // empty when no figure was drawn
  std::string plot_message;       // why not, if not
};

// Throws std::runtime_error (unreadable input, unwritable output).
DetectResult runDetect(const DetectOptions& options);
std::string formatDetectSummary(const DetectResult& result);

// Dominant period [orbits] of y(t) between 0.25 and 10 orbits (0.1 to 4 cycles per orbit): the peak of the amplitude
// spectrum of the mean-removed series (least-squares sinusoid amplitude, on at most 20,000
// points). 0 when the series spans less than two orbits. amplitude: that sinusoid's amplitude.
double dominantPeriodOrbits(const std::vector<double>& t_s, const std::vector<double>& y,
                            double orbit_period_s, double& amplitude);

}  // namespace lfe::sim

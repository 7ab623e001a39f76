// Calibration-field control points (seed 2.3): a synthetic DOM/DEM around each calibration site,
// the control points of one side-swing pass measured in the image with the TRUE camera pose plus
// noise and a few injected outliers, and the control-point file (docs/icd/control-points.md).
// Design and measured figures: docs/design/external-fit.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ground/camera.hpp"

namespace lfe::sim {

struct Site;
struct Manoeuvre;
class ScenarioModel;

// Scenario field "gcp" (docs/icd/scenario-file.md). Off by default: outputs unchanged.
struct GcpOptions {
  bool enabled = false;
  int points = 60;                    // control points per pass
  double window_s = 2.0;              // imaging window centred on the closest approach [s]
  double noise_px = 0.3;              // measurement noise, 1 sigma per coordinate [px]
  double outlier_rate = 0.03;         // fraction of points displaced by an outlier
  double outlier_min_px = 5.0, outlier_max_px = 30.0;  // outlier displacement (radial) [px]
  double terrain_amplitude_m = 40.0;  // hills around the site's height
};

struct ControlPoint {
  int id = 0;
  double lat_deg = 0.0, lon_deg = 0.0, h_m = 0.0;  // WGS84 geodetic
  double line = 0.0, sample = 0.0;                 // measured image position
  bool truth_outlier = false;                      // TRUTH ONLY: displaced on purpose by the simulator
};

struct ControlPointFile {
  std::string site;
  std::string pass_id;
  double t0_gps_s = 0.0;      // time of line 0
  double line_rate_hz = 0.0;  // lines per second (the camera model's)
  std::vector<ControlPoint> points;
};

// Writes / reads the lfe-gcp-1 CSV (docs/icd/control-points.md). Throws std::runtime_error naming
// the file (and the line) on I/O or format errors.
void writeControlPoints(const std::string& path, const ControlPointFile& f);
ControlPointFile readControlPoints(const std::string& path);

// The synthetic DEM of a site: its height plus smooth seeded hills of +/- amplitude (three
// sinusoid products with wavelengths 3-12 km). Deterministic in (site, seed).
HeightFunction siteTerrain(const Site& site, uint64_t seed, double amplitude_m);

// The control points of one pass: a window of window_s seconds of lines centred on the
// manoeuvre's closest approach, points spread over the imaged area (stratified over a grid of
// line and sample cells), located on the DEM with the true pose, projected back with the true
// pose (PushbroomCamera::project), then noise and outliers added. Deterministic in (seed, pass).
ControlPointFile simulatePass(const ScenarioModel& model, const Manoeuvre& m, const GcpOptions& o, uint64_t seed,
                              int pass_index);

}  // namespace lfe::sim

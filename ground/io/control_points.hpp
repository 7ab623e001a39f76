// The control-point file lfe-gcp-1 (docs/icd/control-points.md): the control points of one
// calibration-field pass as the ground's attitude inversion reads them (line, sample measured in
// the image; WGS84 position). The simulator writes it (sim/world/calibration_field).
#pragma once

#include <string>
#include <vector>

namespace lfe::sim {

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

}  // namespace lfe::sim

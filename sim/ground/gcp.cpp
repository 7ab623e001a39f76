#include "ground/gcp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "core/geometry.hpp"
#include "ground/scenario.hpp"

namespace lfe::sim {
namespace {

constexpr char kFormat[] = "lfe-gcp-1";
constexpr char kColumns[] = "id,lat_deg,lon_deg,h_m,line,sample,truth_outlier";

// FNV-1a: a portable hash of the site name for its terrain's seed.
uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

void writeControlPoints(const std::string& path, const ControlPointFile& f) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  std::fprintf(out.get(), "format,%s\nsite,%s\npass_id,%s\nt0_gps_s,%.17g\nline_rate_hz,%.17g\npoints,%zu\n%s\n",
               kFormat, f.site.c_str(), f.pass_id.c_str(), f.t0_gps_s, f.line_rate_hz, f.points.size(), kColumns);
  for (const ControlPoint& p : f.points) {
    std::fprintf(out.get(), "%d,%.12f,%.12f,%.6f,%.6f,%.6f,%d\n", p.id, p.lat_deg, p.lon_deg, p.h_m, p.line, p.sample,
                 p.truth_outlier ? 1 : 0);
  }
  if (std::fflush(out.get()) != 0) throw std::runtime_error("write error in '" + path + "'");
}

ControlPointFile readControlPoints(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open control points '" + path + "'");
  int n_line = 0;
  std::string line;
  auto fail = [&](const std::string& what) -> void {
    throw std::runtime_error("control points '" + path + "' line " + std::to_string(n_line) + ": " + what);
  };
  auto value = [&](const char* key) {
    ++n_line;
    if (!std::getline(in, line)) fail(std::string("missing '") + key + "'");
    const std::string prefix = std::string(key) + ",";
    if (line.rfind(prefix, 0) != 0) fail(std::string("expected '") + key + ",...'");
    return line.substr(prefix.size());
  };
  auto number = [&](const char* key) {
    const std::string v = value(key);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x)) fail(std::string(key) + ": not a finite number");
    return x;
  };
  ControlPointFile f;
  if (value("format") != kFormat) fail(std::string("format must be ") + kFormat);
  f.site = value("site");
  f.pass_id = value("pass_id");
  f.t0_gps_s = number("t0_gps_s");
  f.line_rate_hz = number("line_rate_hz");
  if (!(f.line_rate_hz > 0.0)) fail("line_rate_hz must be positive");
  const double count = number("points");
  ++n_line;
  if (!std::getline(in, line) || line != kColumns) fail(std::string("expected the column header ") + kColumns);
  while (std::getline(in, line)) {
    ++n_line;
    if (line.empty()) continue;
    std::istringstream ss(line);
    std::string c[7];
    int k = 0;
    while (k < 7 && std::getline(ss, c[k], ',')) ++k;
    std::string extra;
    if (k != 7 || std::getline(ss, extra)) fail("expected 7 columns");
    double v[6];
    for (int i = 0; i < 6; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(c[i].c_str(), &end);
      if (c[i].empty() || *end != '\0' || !std::isfinite(v[i])) fail("column " + std::to_string(i + 1) + ": not a finite number");
    }
    if (c[6] != "0" && c[6] != "1") fail("truth_outlier must be 0 or 1");
    if (!(std::fabs(v[1]) <= 90.0 && std::fabs(v[2]) <= 360.0)) fail("latitude or longitude out of range");
    f.points.push_back({static_cast<int>(v[0]), v[1], v[2], v[3], v[4], v[5], c[6] == "1"});
  }
  if (static_cast<double>(f.points.size()) != count) {
    throw std::runtime_error("control points '" + path + "': 'points' says " + std::to_string(static_cast<long>(count)) +
                             ", the file holds " + std::to_string(f.points.size()));
  }
  return f;
}

HeightFunction siteTerrain(const Site& site, uint64_t seed, double amplitude_m) {
  std::mt19937_64 rng(seed ^ fnv1a(site.name));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  struct Hill {
    double kx, ky, px, py, w;
  };
  std::vector<Hill> hills;
  const double weights[3] = {0.5, 0.3, 0.2};  // sum 1: |h - height| <= amplitude
  for (double w : weights) {
    const double lx = 3000.0 + 9000.0 * uni(rng), ly = 3000.0 + 9000.0 * uni(rng);
    hills.push_back({2.0 * kPiHost / lx, 2.0 * kPiHost / ly, 2.0 * kPiHost * uni(rng), 2.0 * kPiHost * uni(rng), w});
  }
  const double lat0 = site.lat_deg * kDegHost, lon0 = site.lon_deg * kDegHost, h0 = site.height_m;
  const double r = kWgs84A_m;
  return [hills, lat0, lon0, h0, r, amplitude_m](double lat, double lon) {
    const double x = (lon - lon0) * std::cos(lat0) * r, y = (lat - lat0) * r;  // east, north [m]
    double h = 0.0;
    for (const Hill& k : hills) h += k.w * std::sin(k.kx * x + k.px) * std::cos(k.ky * y + k.py);
    return h0 + amplitude_m * h;
  };
}

ControlPointFile simulatePass(const ScenarioModel& model, const Manoeuvre& m, const GcpOptions& o, uint64_t seed,
                              int pass_index) {
  const Scenario& s = model.scenario();
  const auto site = std::find_if(s.sites.begin(), s.sites.end(), [&](const Site& x) { return x.name == m.site; });
  if (site == s.sites.end()) throw std::runtime_error("manoeuvre over an unknown site '" + m.site + "'");
  const HeightFunction terrain = siteTerrain(*site, seed, o.terrain_amplitude_m);
  ControlPointFile f;
  f.site = m.site;
  char id[16];
  std::snprintf(id, sizeof id, "p%03d", pass_index);
  f.pass_id = id;
  f.t0_gps_s = m.t_centre_gps_s - 0.5 * o.window_s;
  f.line_rate_hz = s.camera_model.line_rate_hz;
  const PushbroomCamera cam(s.camera_model, truthPose(model), model.frames(), f.t0_gps_s);
  const double lines = o.window_s * f.line_rate_hz;
  const double samples = s.camera_model.detectors - 1.0;

  std::mt19937_64 rng(seed ^ 0x6763702d70617373ull ^ (static_cast<uint64_t>(pass_index) * 0x9e3779b97f4a7c15ull));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  // Stratified: one point per cell of a cols x rows grid over (sample, line), cells in order.
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(o.points))));
  const int rows = (o.points + cols - 1) / cols;
  for (int k = 0; k < o.points; ++k) {
    const double line = lines * ((k / cols) + uni(rng)) / rows;
    const double sample = samples * ((k % cols) + uni(rng)) / cols;
    GroundPoint g;
    ImagePoint ip;
    if (cam.locate(line, sample, terrain, g) != CameraStatus::Ok || cam.project(g.itrf_m, ip, line) != CameraStatus::Ok) {
      throw std::runtime_error("control point " + std::to_string(k) + " of pass " + f.pass_id + " (" + m.site +
                               "): the camera cannot image it");
    }
    ControlPoint p;
    p.id = k + 1;
    p.lat_deg = g.lat_rad / kDegHost;
    p.lon_deg = g.lon_rad / kDegHost;
    p.h_m = g.h_m;
    p.line = ip.line + o.noise_px * gauss(rng);
    p.sample = ip.sample + o.noise_px * gauss(rng);
    f.points.push_back(p);
  }
  // Outliers: round(rate * N) distinct points, displaced radially by U(min, max) px in a random direction.
  const int n_out = static_cast<int>(std::lround(o.outlier_rate * o.points));
  std::vector<int> order(f.points.size());
  std::iota(order.begin(), order.end(), 0);
  for (int k = 0; k < n_out && k < static_cast<int>(order.size()); ++k) {
    const int j = k + static_cast<int>(uni(rng) * (order.size() - k));
    std::swap(order[k], order[std::min<size_t>(j, order.size() - 1)]);
    ControlPoint& p = f.points[order[k]];
    const double r = o.outlier_min_px + (o.outlier_max_px - o.outlier_min_px) * uni(rng);
    const double a = 2.0 * kPiHost * uni(rng);
    p.line += r * std::cos(a);
    p.sample += r * std::sin(a);
    p.truth_outlier = true;
  }
  return f;
}

}  // namespace lfe::sim

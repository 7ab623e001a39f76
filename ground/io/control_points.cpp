#include "io/control_points.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace lfe::sim {
namespace {

constexpr char kFormat[] = "lfe-gcp-1";
constexpr char kColumns[] = "id,lat_deg,lon_deg,h_m,line,sample,truth_outlier";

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

}  // namespace lfe::sim

#include "inversion/board_pose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "common/types.hpp"
#include "math/rotation.hpp"

namespace lfe::sim {
namespace {

// A decimal number, or with hex the 16 hex digits of an IEEE-754 bit pattern (lfe-sim replay --hex).
double parseNumber(const std::string& cell, bool hex) {
  size_t used = 0;
  if (!hex) return std::stod(cell, &used);
  const uint64_t bits = std::stoull(cell, &used, 16);
  if (used != 16) throw std::invalid_argument("not 16 hex digits");
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void appendReplayCsv(const std::string& path, std::vector<BoardAttitudeRow>& rows) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open replay '" + path + "'");
  std::string line;
  std::getline(f, line);
  if (line.rfind("t_gps_s,qw,qx,qy,qz,mode,flags", 0) != 0) {
    throw std::runtime_error("'" + path + "' is not a replay CSV (lfe-sim replay --out)");
  }
  const bool hex = line.find("iba_dev_ab_rad") != std::string::npos;
  const size_t first = rows.size();
  size_t row = 1;
  while (std::getline(f, line)) {
    ++row;
    std::stringstream ss(line);
    std::string c[7];
    for (std::string& cell : c) std::getline(ss, cell, ',');
    try {
      const WireQuat w{parseNumber(c[1], hex), parseNumber(c[2], hex), parseNumber(c[3], hex), parseNumber(c[4], hex)};
      const auto flags = static_cast<uint16_t>(std::stoul(c[6], nullptr, 16));
      rows.push_back({parseNumber(c[0], hex), math::toEigen(w), flags});
    } catch (const std::exception&) {
      throw std::runtime_error("'" + path + "' row " + std::to_string(row) + ": malformed");
    }
  }
  for (size_t i = std::max<size_t>(first, 1); i < rows.size(); ++i) {
    if (!(rows[i].t_gps_s > rows[i - 1].t_gps_s)) {
      throw std::runtime_error("'" + path + "' row " + std::to_string(i - first + 2) +
                               ": epoch not after the previous one (replays in time order)");
    }
  }
}

}  // namespace

BoardAttitude::BoardAttitude(std::vector<BoardAttitudeRow> rows, double max_gap_s)
    : rows_(std::move(rows)), max_gap_s_(max_gap_s) {
  for (size_t i = 1; i < rows_.size(); ++i) {
    if (!(rows_[i].t_gps_s > rows_[i - 1].t_gps_s)) throw std::invalid_argument("board attitude: times not increasing");
  }
}

BoardAttitude BoardAttitude::fromReplayCsv(const std::string& path, double max_gap_s) {
  return fromReplayCsvs({path}, max_gap_s);
}

BoardAttitude BoardAttitude::fromReplayCsvs(const std::vector<std::string>& paths, double max_gap_s) {
  std::vector<BoardAttitudeRow> rows;
  for (const std::string& p : paths) appendReplayCsv(p, rows);
  return BoardAttitude(std::move(rows), max_gap_s);
}

Quat BoardAttitude::at(double t0, double dt) const {
  // The first row after t0 + dt, compared as (t_i - t0) - dt: no rounded sum.
  const auto it = std::upper_bound(rows_.begin(), rows_.end(), 0.0, [t0, dt](double, const BoardAttitudeRow& r) {
    return (r.t_gps_s - t0) - dt > 0.0;
  });
  if (it == rows_.begin() || it == rows_.end()) {
    throw BoardAttitudeUnavailable("board attitude: no replay rows around t = " + std::to_string(t0 + dt));
  }
  const BoardAttitudeRow& a = *(it - 1);
  const BoardAttitudeRow& b = *it;
  if (!(a.flags & out_flags::kAttitudeValid) || !(b.flags & out_flags::kAttitudeValid)) {
    throw BoardAttitudeUnavailable("board attitude: a row around t = " + std::to_string(t0 + dt) +
                                   " has no valid attitude");
  }
  const double span = b.t_gps_s - a.t_gps_s;
  if (span > max_gap_s_) {
    throw BoardAttitudeUnavailable("board attitude: rows " + std::to_string(span) + " s apart around t = " +
                                   std::to_string(t0 + dt));
  }
  const double frac = ((t0 - a.t_gps_s) + dt) / span;  // Eigen's slerp takes the shorter arc
  return a.q_j2000_from_cam.slerp(frac, b.q_j2000_from_cam).normalized();
}

PoseFunction boardPose(const BoardAttitude& attitude, PoseFunction position) {
  return [&attitude, position = std::move(position)](double t0, double dt) {
    CameraPose p = position(t0, dt);
    p.q_gcrs_from_body = attitude.at(t0, dt);
    p.q_body_from_cam = Quat::Identity();
    return p;
  };
}

}  // namespace lfe::sim

#include "io/plan_file.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "geometry/geometry.hpp"
#include "io/file_io.hpp"
#include "io/line_reader.hpp"

namespace lfe::sim {
namespace {

constexpr char kFormat[] = "lfe-plan-1";
constexpr char kColumns[] = "site,t_centre_gps_s,roll_deg,t_begin_gps_s,t_end_gps_s,hold_s";

}  // namespace

std::vector<PlannedManoeuvre> readPlanFile(const std::string& path) {
  LineReader in(path, "plan file");
  in.format(kFormat);
  const long long count = in.count("manoeuvres");
  const std::vector<std::string> names = in.columns(kColumns);
  std::string line;
  std::vector<PlannedManoeuvre> plan;
  while (in.next(line)) {
    if (line.empty()) continue;
    const std::vector<std::string> c = splitCells(line);
    if (c.size() != names.size()) in.fail("", "expected 6 columns, found " + std::to_string(c.size()));
    if (c[0].empty()) in.fail(names[0], "empty");
    double x[6];
    for (int k = 1; k < 6; ++k) x[k] = in.number(c[k], names[k]);
    PlannedManoeuvre m{c[0], x[1], x[2] * kDegHost, x[3], x[4], x[5]};
    if (!(std::fabs(x[2]) <= 90.0)) in.fail(names[2], "out of range [-90, 90]");
    if (!(m.hold_s >= 0.0)) in.fail(names[5], "must not be negative");
    if (!(m.t_begin_gps_s <= m.t_centre_gps_s - 0.5 * m.hold_s)) in.fail(names[3], "after the hold begins");
    if (!(m.t_end_gps_s >= m.t_centre_gps_s + 0.5 * m.hold_s)) in.fail(names[4], "before the hold ends");
    if (!plan.empty() && !(m.t_begin_gps_s >= plan.back().t_end_gps_s)) {
      in.fail(names[3], "before the previous manoeuvre ends (one manoeuvre at a time, in time order)");
    }
    plan.push_back(m);
  }
  if (static_cast<long long>(plan.size()) != count) {
    throw std::runtime_error("plan file '" + path + "': 'manoeuvres' says " + std::to_string(count) +
                             ", the file holds " + std::to_string(plan.size()));
  }
  return plan;
}

void writePlanFile(const std::string& path, const std::vector<PlannedManoeuvre>& plan) {
  std::string text = std::string("format,") + kFormat + "\nmanoeuvres," + std::to_string(plan.size()) + "\n" +
                     kColumns + "\n";
  char buf[256];
  for (const PlannedManoeuvre& m : plan) {
    if (m.site.empty() || m.site.find_first_of(",\n\r") != std::string::npos) {
      throw std::runtime_error("plan file '" + path + "': site name '" + m.site + "' is empty or holds a comma");
    }
    std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%.17g,%.17g\n", m.t_centre_gps_s, m.roll_rad / kDegHost,
                  m.t_begin_gps_s, m.t_end_gps_s, m.hold_s);
    text += m.site + buf;
  }
  writeTextFile(path, text);
}

const PlannedManoeuvre* findManoeuvre(const std::vector<PlannedManoeuvre>& plan, const std::string& site,
                                      double t_gps_s) {
  for (const PlannedManoeuvre& m : plan) {
    if (m.site == site && m.t_begin_gps_s <= t_gps_s && t_gps_s <= m.t_end_gps_s) return &m;
  }
  return nullptr;
}

}  // namespace lfe::sim

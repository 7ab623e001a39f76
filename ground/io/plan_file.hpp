// The side-swing plan lfe-plan-1 (docs/icd/plan-file.md): the imaging manoeuvres the operations
// centre commanded: the site, the closest approach, the roll held around it and for how long, the
// slews' begin and end. The ground's attitude inversion takes the pass's centre and hold (its
// smoothing window) and the held roll (the body attitude that turns the GPS lever arm) from it.
// lfe-sim generate writes its scenario's plan into it (manoeuvres.csv).
#pragma once

#include <string>
#include <vector>

namespace lfe::sim {

struct PlannedManoeuvre {
  std::string site;
  double t_centre_gps_s = 0.0;  // closest approach
  double roll_rad = 0.0;        // about body x, held over [t_centre - hold/2, t_centre + hold/2]
  double t_begin_gps_s = 0.0;   // first slew begins
  double t_end_gps_s = 0.0;     // second slew ends
  double hold_s = 0.0;

  bool holds(double t_gps_s) const {
    return t_gps_s >= t_centre_gps_s - 0.5 * hold_s && t_gps_s <= t_centre_gps_s + 0.5 * hold_s;
  }
};

// Throws std::runtime_error naming the file, the line and the field on any error.
std::vector<PlannedManoeuvre> readPlanFile(const std::string& path);
// Every number as %.17g (the roll in degrees), so that the file reads back to within an ulp.
void writePlanFile(const std::string& path, const std::vector<PlannedManoeuvre>& plan);

// The manoeuvre over site whose slews bracket t (t_begin <= t <= t_end), or nullptr.
const PlannedManoeuvre* findManoeuvre(const std::vector<PlannedManoeuvre>& plan, const std::string& site,
                                      double t_gps_s);

}  // namespace lfe::sim

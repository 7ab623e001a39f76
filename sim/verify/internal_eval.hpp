// Assessment of an internal-datum model against the simulator's truth (docs/design/ground-fit.md,
// FIT-1xx): for every mode, the disagreement of that mode's datum from the reference datum
// without and with the model, and the attitude jump at mode switches.
//
// Definitions (all angles are rotation angles of the exact composed rotations, arcsec):
// - a mode's datum error: E_m = D(true_m) D(model_m)^-1, D = the ICD's datum rotation
//   (without the model: D(true_m)); ABC is the fusion (fsw fuseAttitudes) of the three pair errors,
//   as the board fuses the corrected pair attitudes;
// - a mode "occurs" at a truth epoch when all its heads are visible (truth column heads_visible);
//   before/after_rms_arcsec are RMS over those epochs;
// - a mode switch is a change of the visible-head set between consecutive truth epochs (both
//   non-empty); the jump is the angle of E_old^-1 E_new.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "table/table.hpp"

namespace lfe::sim {

struct ModeAssessment {
  std::string mode;  // AB, AC, BC, A, B, C, ABC
  uint64_t epochs = 0;
  double before_rms_arcsec = 0.0, after_rms_arcsec = 0.0;
  double before_max_arcsec = 0.0, after_max_arcsec = 0.0;
};

struct InternalAssessment {
  std::vector<ModeAssessment> modes;  // modes that occur, in the order AB AC BC A B C ABC
  uint64_t epochs = 0;
  uint64_t switches = 0;
  double jump_max_before_arcsec = 0.0, jump_max_after_arcsec = 0.0;
  double jump_rms_before_arcsec = 0.0, jump_rms_after_arcsec = 0.0;
};

// truth_csv: truth/day-NN.csv files of lfe-sim generate. model: the sets to apply (those absent in
// set_mask are zero, as on board). Throws std::runtime_error for unreadable or malformed files.
InternalAssessment assessInternal(const std::vector<std::string>& truth_csv, const CoefficientTable& model);

}  // namespace lfe::sim

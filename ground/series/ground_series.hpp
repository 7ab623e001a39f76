// Ground series: recorded telemetry (one or more packet-stream files, in time order) read into
// attitudes at common epochs, with the board's own code for every step that the board also does:
// hal's framing (RecordedStream, time-gated as in replay) and codec, the compensator's input
// checks and counters (a table-less Compensator stepped once per delivery step, so its time
// windows apply), fsw's pair / single-head attitude, inter-boresight deviation, argument of
// latitude and its propagation, and the datum angles. Requirement IDs: docs/design/ground-fit.md
// (GND-xxx).
//
// Epochs are multiples of 1 / rate_hz in GPS time. At each epoch every head is interpolated
// between its two bracketing accepted samples (slerp; samples farther apart than the mission's
// max_interpolation_gap_s are not bridged; no extrapolation: the ground has the later samples).
// The phase is the board's: the newest accepted GPS fix received by the epoch in replay (time tag
// up to t + replay_lag_s), propagated to t with fsw's propagatePhase, unavailable beyond
// gps_max_age_s.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/eigen.hpp"
#include "compensator/compensator.hpp"
#include "io/mission.hpp"
#include "host/recorded_stream.hpp"
#include "table/table.hpp"

namespace lfe::sim {

// The mode sets an internal fit produces, in SetId order: AB, AC, BC, A, B, C.
constexpr int kModeSetCount = 6;

struct GroundEpoch {
  double t_s;                   // [s GPS] epoch
  unsigned head_mask;           // bit h: head h aligned to t
  unsigned datum_mask;          // bit s (SetId s < kModeSetCount): q_j2000_from_datum[s] formed
  bool phase_valid;
  double u_rad;                 // [rad] argument of latitude at t, [0, 2 pi) (0 when !phase_valid)
  int64_t orbit;                // whole revolutions of u since the first phased epoch
  Quat q_j2000_from_sensor[kHeadCount];
  // Per mode set: the pair's virtual body frame (AB, AC, BC) or the single head's body frame.
  Quat q_j2000_from_datum[kModeSetCount];
  double iba_deviation_rad[kPairCount];  // [rad] inter-boresight angle minus nominal (pair formed)
};

// Datum conversion of one mode onto the reference pair at this epoch (Wang et al. 2.2):
// R_ref_from_mode = R_j2000_from_ref^T R_j2000_from_mode as [yaw, roll, pitch] (fsw datumAngles).
// These are exactly the angles the board's datum set for that mode must produce: its
// applyDatumCorrection(q_j2000_from_mode, angles) gives q_j2000_from_ref. False when the mode's
// or the reference's datum is not formed at this epoch, or mode is the reference itself.
bool datumConversion(const GroundEpoch& e, SetId mode, Pair reference, double angles_rad[3]);

struct GroundSeriesOptions {
  std::vector<std::string> telemetry_paths;  // any order: processed in order of first time tag
  Mission mission = defaultMission();
  double rate_hz = 1.0;                      // epochs per second
  std::function<void(double)> progress;      // fraction of all bytes read, about every 1 %
};

struct GroundSeriesSummary {
  std::vector<std::string> files;   // in processing order
  hal::host::StreamStats stream;    // summed over the files
  CompensatorCounters counters{};   // packets accepted / rejected by source and reason
  uint64_t epochs = 0;              // epochs with at least one head aligned
  uint64_t epochs_by_heads[8] = {}; // by head mask
  uint64_t epochs_without_phase = 0;
  double t_first_s = 0.0, t_last_s = 0.0;  // first and last epoch with a head
  double mean_u_rate_rad_s = 0.0;   // mean of the accepted GPS fixes' u rates (0: no fix)
  uint64_t accepted() const;
  uint64_t rejected() const;
};

// Streams the files (bounded memory: a few samples per head), calls on_epoch for every epoch at
// which at least one head is aligned. Throws std::runtime_error naming the file when one cannot
// be opened or holds no time-tagged packet, or when the mission configuration is refused.
GroundSeriesSummary readGroundSeries(const GroundSeriesOptions& options,
                                     const std::function<void(const GroundEpoch&)>& on_epoch);

// Packet accounting lines (received = accepted + rejected, by reason and source; bytes).
std::string formatPacketSummary(const GroundSeriesSummary& s);

}  // namespace lfe::sim

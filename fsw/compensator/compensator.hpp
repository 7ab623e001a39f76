// The on-board LFE compensator: one cycle of docs/conventions.md "Cycle".
// Requirement IDs: docs/design/compensator.md (CMP-xxx).
//
// Use: configure() once; installTable() at start, or through the uplink's table service at a
// cycle boundary (fsw/uplink, docs/design/uplink.md);
// then per cycle: ingestStar()/ingestGps() for every decoded input that arrived, countRejected()
// for every packet a decoder refused, and step(t_epoch) once. No heap, no exceptions; every
// input is counted exactly once (accepted, or rejected with one reason).
#pragma once

#include <cstdint>

#include "attitude/attitude.hpp"
#include "common/config.hpp"
#include "common/eigen.hpp"
#include "common/types.hpp"
#include "model/fourier.hpp"
#include "phase/phase.hpp"
#include "table/table.hpp"

namespace lfe {

struct CompensatorConfig {
  WireQuat q_body_from_sensor[kHeadCount];  // nominal head installations (A, B, C)
  double max_interpolation_gap_s;  // [s] bracketing samples farther apart: head not interpolated
  double max_extrapolation_s;      // [s] epoch beyond the newest sample by more: head unavailable
  double min_extrapolation_base_s; // [s] the newest two samples must be this far apart to
                                   //     extrapolate (bounds the noise gain (t - t0) / (t1 - t0))
  double max_sample_age_s;         // [s] samples older than (last epoch - this) are Stale
  double max_future_s;             // [s] samples newer than (last epoch + this) are OutOfRange
  double gps_max_age_s;            // [s] phase from GPS older than this: phase unavailable
  double gps_fresh_s;              // [s] phase from GPS older than this is flagged propagated
  double iba_alarm_rad;            // [rad] |inter-boresight angle - nominal| alarm limit
};

// Defaults for a 10 Hz head / 1 Hz GPS configuration (fsw/common/config.hpp, documented in
// docs/design/compensator.md).
CompensatorConfig defaultCompensatorConfig();

enum class ConfigStatus : uint8_t { Ok = 0, BadQuaternion = 1, DegeneratePair = 2, BadLimit = 3 };

struct CycleOutput {
  double t_s;                         // [s GPS] cycle epoch
  WireQuat q_j2000_from_cam;          // camera attitude (identity when mode None)
  Mode mode;                          // heads used
  uint16_t flags;                     // out_flags
  uint16_t table_id;                  // 0: none applied
  double phase_rad;                   // [rad] u used for the model (0 when unavailable)
  uint8_t extrapolated_mask;          // bit h: head h extrapolated
  uint8_t iba_valid_mask;             // bit p: pair p measured this cycle
  double iba_deviation_rad[kPairCount];        // [rad] inter-boresight angle minus nominal
  double internal_correction_rad[kAxisCount];  // [rad] applied yaw, roll, pitch (mode -> ref)
  double external_correction_rad[kAxisCount];  // [rad] applied yaw, roll, pitch (ref -> cam)
};

struct CompensatorCounters {
  uint32_t accepted[kSourceCount];
  uint32_t rejected[kSourceCount][kRejectCount];
  uint32_t cycles;
  uint32_t cycles_by_mode[8];
};

class Compensator {
 public:
  Compensator();

  ConfigStatus configure(const CompensatorConfig& config);

  // Two table slots: the active one, which the cycle applies (table()), and the standby one,
  // which a loader fills and checks while the cycle runs on the active one. Making the standby
  // active switches an index at a cycle boundary: no copy, whatever the table's size.
  //
  // Validate a coefficient table image, decode it into the standby slot and make that active.
  // The active table stays on failure. No decoded copy on the stack (TBL-015). It overwrites the
  // standby slot: not for use while a table service holds a validated standby (on board it runs
  // only at start, TableStore::restore).
  TableStatus installTable(const uint8_t* image, size_t length);
  // The standby slot, for the uplink's table service (fsw/uplink, docs/design/uplink.md
  // "Atomic switch, bounded"), which decodes and checks a table into it over several cycles and
  // seals it by its CRC-32. The cycle never reads it.
  CoefficientTable& standbyTable() { return tables_[active_ ^ 1u]; }
  const CoefficientTable& standbyTable() const { return tables_[active_ ^ 1u]; }
  // The bounded switch: the standby slot becomes the active table (the previous active one the
  // standby) and the set plan is made; no decode, no check of the coefficients. Nothing changes
  // if the header fields the cycle indexes by are out of range (BadHarmonicCount, BadReference,
  // BadPhaseSource, BadSetMask).
  TableStatus activateStandby();
  bool hasTable() const { return has_table_; }
  const CoefficientTable& table() const { return tables_[active_]; }

  // Inputs. Both return the reason (None = accepted) and count it.
  Reject ingestStar(const StarSample& sample);
  Reject ingestGps(const GpsFix& fix);
  // A packet the decoder refused.
  void countRejected(Source source, Reject reason);

  // One cycle at epoch t_s (strictly increasing from cycle to cycle).
  void step(double t_s, CycleOutput& out);

  const CompensatorCounters& counters() const { return counters_; }
  const CompensatorConfig& config() const { return config_; }

 private:
  // Samples kept per head (config.hpp; 8: 0.8 s at 10 Hz, enough to bracket an epoch with arrival
  // lags up to about 0.6 s, docs/design/compensator.md).
  static constexpr unsigned kHistory = config::kHeadHistory;

  // One accepted sample: time and quaternion side by side (one index per slot).
  struct Sample {
    double t_s;
    WireQuat q_j2000_from_sensor;  // as received, in the wire order (the decoder bounds
                                   // | |q| - 1 | by 1e-6); converted (toEigen) where aligned
  };

  // The newest samples of one head in a ring: sample i (0 = oldest, n - 1 = newest; times
  // strictly increasing) is slot[(first + i) % kHistory].
  struct HeadHistory {
    Sample slot[kHistory];
    double newest_t_s;  // time of the newest sample; -infinity while there is none
    unsigned first;
    unsigned n;
    const Sample& at(int i) const { return slot[(first + static_cast<unsigned>(i)) % kHistory]; }
  };

  // The datum sets a cycle of one mode applies, in evaluation order, and where each use finds its
  // entry (-1: none). Built per cycle, or once per table for the three-head mode (abc_plan_).
  struct SetPlan {
    uint8_t id[kMaxSetsPerCycle];  // SetId of entry k
    int8_t count;
    int8_t pair_idx[kPairCount];   // three heads: each corrected pair's entry
    int8_t mode_idx;               // the two-head pair's, single head's or ABC residual entry
    int8_t ext_idx;                // the reference-to-camera entry
    bool calibrated;               // every set the mode needs is in the table
  };
  static SetPlan emptyPlan();  // nothing applies: no entries, every index -1, calibrated
  static void planSets(const CoefficientTable& table, unsigned used, unsigned pair_mask,
                       SetPlan& plan);

  bool alignHead(int head, double t_s, Quat& q_out, bool& extrapolated) const;
  bool phaseAt(double t_s, double& u_rad, uint16_t& flags) const;

  CompensatorConfig config_;  // the single-head mode normalises its installations when used
  PairGeometry pair_geometry_[kPairCount];
  bool configured_;

  bool has_table_;
  SetPlan abc_plan_;   // planSets for three heads and three pairs, made when the table is installed

  HeadHistory heads_[kHeadCount];
  bool have_gps_;
  double gps_t_s_;
  OrbitPhase gps_phase_;  // u, its phasor and rate at gps_t_s_

  bool have_epoch_;
  double last_epoch_s_;
  double stale_before_s_;   // samples older than this are Stale (last epoch - max_sample_age_s)
  double future_after_s_;   // samples newer than this are OutOfRange (last epoch + max_future_s)

  CompensatorCounters counters_;

  // Last, so that the members above stay within the short load offsets of the flight targets.
  CoefficientTable tables_[2];  // active: tables_[active_]; standby: the other
  unsigned active_;
};

}  // namespace lfe

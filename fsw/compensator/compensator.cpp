#include "compensator/compensator.hpp"

#include <cmath>
#include <limits>

#include "math/rotation.hpp"
#include "model/fourier.hpp"
#include "phase/phase.hpp"
#include "common/portability.hpp"

namespace lfe {
namespace {

constexpr double kQuatConfigTolerance = 1e-9;
constexpr double kNoLimit_s = 1e300;  // time-tag limits before the first epoch

inline bool bit(unsigned mask, int i) { return ((mask >> i) & 1u) != 0u; }

// Linear interpolation (and, for alpha > 1, extrapolation) between unit quaternions, sign-aligned,
// NOT normalised: normalised, it is nlerp, which over one sample interval (~1e-4 rad) equals slerp
// to ~1e-13 rad. Its norm is 1 - O(angle^2): the boresight takes it as it is (boresightOfScaled
// divides by |q|^2), and the single-head path normalises it (math::normalised).
Quat lerp(const WireQuat& q0, const WireQuat& q1, double alpha) {
  const double dot = q0.w * q1.w + q0.x * q1.x + q0.y * q1.y + q0.z * q1.z;
  const double a0 = 1.0 - alpha;
  const double a1 = dot < 0.0 ? -alpha : alpha;
  return Quat(a0 * q0.w + a1 * q1.w, a0 * q0.x + a1 * q1.x, a0 * q0.y + a1 * q1.y,
              a0 * q0.z + a1 * q1.z);
}

int pairOf(unsigned mask) {
  switch (mask) {
    case 3u: return static_cast<int>(Pair::AB);
    case 5u: return static_cast<int>(Pair::AC);
    default: return static_cast<int>(Pair::BC);
  }
}

int headCount(unsigned mask) {
  return static_cast<int>((mask & 1u) + ((mask >> 1) & 1u) + ((mask >> 2) & 1u));
}

int headOf(unsigned mask) { return mask == 1u ? 0 : (mask == 2u ? 1 : 2); }

// CMP-013: a new fix's argument of latitude must agree with the last accepted fix's propagated to
// it. On a LEO orbit the two differ by far less over gps_max_age_s (osculating rate: e n^2 dt^2,
// 4e-4 rad at e = 0.1 and 60 s; J2 and GPS noise below 1e-4 rad); a larger step is a position
// jump that the orbit-plane check cannot see, and 1e-3 rad of phase moves a correction by < 0.1".
constexpr double kMaxGpsPhaseStep_rad = config::kMaxGpsPhaseStep_rad;

bool phaseContinues(const OrbitPhase& last, double dt_s, double u_rad) {
  const double d = wrapTwoPi(u_rad - propagatePhase(last.u_rad, last.u_rate_rad_s, dt_s));
  return d <= kMaxGpsPhaseStep_rad || d >= math::kTwoPi - kMaxGpsPhaseStep_rad;
}

bool isUnit(const WireQuat& q) {
  const double n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  return std::isfinite(n2) && std::fabs(n2 - 1.0) <= kQuatConfigTolerance;
}

// Every field of a cycle's output 0 (the output of a cycle without an epoch).
void clearOutput(CycleOutput& out) {
  out.t_s = 0.0;
  out.q_j2000_from_cam = WireQuat{0.0, 0.0, 0.0, 0.0};
  out.mode = Mode::None;
  out.flags = 0;
  out.table_id = 0;
  out.phase_rad = 0.0;
  out.extrapolated_mask = 0;
  out.iba_valid_mask = 0;
  for (int i = 0; i < kPairCount; ++i) {
    out.iba_deviation_rad[i] = 0.0;
  }
  for (int i = 0; i < kAxisCount; ++i) {
    out.internal_correction_rad[i] = 0.0;
    out.external_correction_rad[i] = 0.0;
  }
}

}  // namespace

CompensatorConfig defaultCompensatorConfig() {
  CompensatorConfig c{};
  for (int h = 0; h < kHeadCount; ++h) {
    c.q_body_from_sensor[h] = WireQuat{1.0, 0.0, 0.0, 0.0};
  }
  c.max_interpolation_gap_s = config::kMaxInterpolationGap_s;
  c.max_extrapolation_s = config::kMaxExtrapolation_s;
  c.min_extrapolation_base_s = config::kMinExtrapolationBase_s;
  c.max_sample_age_s = config::kMaxSampleAge_s;
  c.max_future_s = config::kMaxFuture_s;
  c.gps_max_age_s = config::kGpsMaxAge_s;
  c.gps_fresh_s = config::kGpsFresh_s;
  c.iba_alarm_rad = config::kIbaAlarm_arcsec * kRadPerArcsec;
  return c;
}

Compensator::Compensator()
    : config_(defaultCompensatorConfig()),
      pair_geometry_(),
      configured_(false),
      has_table_(false),
      abc_plan_(emptyPlan()),
      heads_(),
      have_gps_(false),
      gps_t_s_(0.0),
      gps_phase_{0.0, 1.0, 0.0, 0.0},
      have_epoch_(false),
      last_epoch_s_(0.0),
      stale_before_s_(-kNoLimit_s),
      future_after_s_(kNoLimit_s),
      counters_(),
      tables_(),
      active_(0u) {
  for (int h = 0; h < kHeadCount; ++h) {
    heads_[h].newest_t_s = -std::numeric_limits<double>::infinity();
  }
}

ConfigStatus Compensator::configure(const CompensatorConfig& config) {
  for (int h = 0; h < kHeadCount; ++h) {
    if (!isUnit(config.q_body_from_sensor[h])) {
      return ConfigStatus::BadQuaternion;
    }
  }
  if (!(config.max_interpolation_gap_s > 0.0) || !(config.max_extrapolation_s >= 0.0) ||
      !(config.min_extrapolation_base_s > 0.0) ||
      !(config.max_sample_age_s > 0.0) || !(config.max_future_s > 0.0) || !(config.gps_max_age_s > 0.0) ||
      !(config.gps_fresh_s > 0.0) || !(config.iba_alarm_rad > 0.0)) {
    return ConfigStatus::BadLimit;
  }
  Quat q[kHeadCount];
  Vec3 b_body[kHeadCount];
  for (int h = 0; h < kHeadCount; ++h) {
    q[h] = math::toEigen(config.q_body_from_sensor[h]).normalized();
    b_body[h] = math::boresightOf(q[h]);
  }
  PairGeometry geometry[kPairCount];
  for (int p = 0; p < kPairCount; ++p) {
    if (!makePairGeometry(b_body[static_cast<int>(kPairFirst[p])],
                          b_body[static_cast<int>(kPairSecond[p])], geometry[p])) {
      return ConfigStatus::DegeneratePair;
    }
  }
  config_ = config;
  for (int p = 0; p < kPairCount; ++p) {
    pair_geometry_[p] = geometry[p];
  }
  configured_ = true;
  return ConfigStatus::Ok;
}

// Validated first, then decoded into the standby slot: no second CoefficientTable (1,688 bytes)
// on the stack, and the active table is untouched unless the image is valid (decodeTable cannot
// fail on an image validateTable has just accepted, and a decoded table passes activateStandby's
// header checks).
TableStatus Compensator::installTable(const uint8_t* image, size_t length) {
  TableStatus status = validateTable(image, length, nullptr);
  if (status == TableStatus::Ok) {
    status = decodeTable(image, length, standbyTable());
  }
  if (status == TableStatus::Ok) {
    status = activateStandby();
  }
  return status;
}

void Compensator::countRejected(Source source, Reject reason) {
  const int s = static_cast<int>(source) < kSourceCount ? static_cast<int>(source)
                                                        : static_cast<int>(Source::Unknown);
  // A reason outside the enum (a caller's bug) still counts as a rejection, never as accepted.
  const int r = static_cast<int>(reason) < kRejectCount ? static_cast<int>(reason)
                                                        : static_cast<int>(Reject::OutOfRange);
  if (r == 0) {
    ++counters_.accepted[s];
  } else {
    ++counters_.rejected[s][r];
  }
}

Reject Compensator::ingestStar(const StarSample& sample) {
  const unsigned h = static_cast<unsigned>(sample.head);
  if (h >= static_cast<unsigned>(kHeadCount)) {
    countRejected(Source::Unknown, Reject::WrongApid);
    return Reject::WrongApid;
  }
  HeadHistory& hist = heads_[h];
  Reject reason = Reject::None;
  // The checks in their documented order (docs/design/compensator.md): two of them give
  // OutOfRange, in different places of the order.
  // NOLINTBEGIN(bugprone-branch-clone)
  if ((sample.status & star_status::kAttitudeValid) == 0u) {
    reason = Reject::SensorInvalid;
  } else if (!std::isfinite(sample.t_s)) {
    reason = Reject::OutOfRange;
  } else if (!(sample.t_s > hist.newest_t_s)) {  // -infinity when empty
    reason = Reject::OutOfOrder;
  } else if (sample.t_s < stale_before_s_) {
    reason = Reject::Stale;
  } else if (sample.t_s > future_after_s_) {
    reason = Reject::OutOfRange;
  }
  // NOLINTEND(bugprone-branch-clone)
  if (reason != Reject::None) {
    ++counters_.rejected[h][static_cast<unsigned>(reason)];
    return reason;
  }
  // Stored as received (alignment hands on an unnormalised interpolation or the sample itself).
  unsigned k;  // the slot the sample goes to
  if (hist.n == kHistory) {
    k = hist.first;  // overwrite the oldest
    hist.first = (k + 1u) % kHistory;
  } else {
    k = (hist.first + hist.n) % kHistory;
    ++hist.n;
  }
  hist.slot[k].t_s = sample.t_s;
  hist.slot[k].q_j2000_from_sensor = sample.q_j2000_from_sensor;
  hist.newest_t_s = sample.t_s;
  ++counters_.accepted[h];
  return Reject::None;
}

Reject Compensator::ingestGps(const GpsFix& fix) {
  Reject reason = Reject::None;
  OrbitPhase phase{0.0, 1.0, 0.0, 0.0};
  // The checks in their documented order (docs/design/compensator.md): several give OutOfRange.
  // NOLINTBEGIN(bugprone-branch-clone)
  if ((fix.status & gps_status::kFixValid) == 0u) {
    reason = Reject::SensorInvalid;
  } else if (!std::isfinite(fix.t_s)) {
    reason = Reject::OutOfRange;
  } else if (have_gps_ && !(fix.t_s > gps_t_s_)) {
    reason = Reject::OutOfOrder;
  } else if (have_epoch_ && fix.t_s < last_epoch_s_ - config_.gps_max_age_s) {
    reason = Reject::Stale;
  } else if (have_epoch_ && fix.t_s > last_epoch_s_ + config_.max_future_s) {
    reason = Reject::OutOfRange;
  } else if (!orbitPhaseOf(fix.r_ecef_m, fix.v_ecef_m_s, phase)) {
    reason = Reject::OutOfRange;
  } else if (have_gps_ && fix.t_s - gps_t_s_ <= config_.gps_max_age_s &&
             !phaseContinues(gps_phase_, fix.t_s - gps_t_s_, phase.u_rad)) {
    reason = Reject::OutOfRange;  // a position jump (CMP-013)
  }
  // NOLINTEND(bugprone-branch-clone)
  if (reason == Reject::None) {
    have_gps_ = true;
    gps_t_s_ = fix.t_s;
    gps_phase_ = phase;
  }
  countRejected(Source::Gps, reason);
  return reason;
}

bool Compensator::alignHead(int head, double t_s, Quat& q_out, bool& extrapolated) const {
  const HeadHistory& hist = heads_[head];
  const int n = static_cast<int>(hist.n);
  extrapolated = false;
  // p: the first sample (oldest first) not before the epoch, n if none. Searched from the newest,
  // since only the few samples received after the epoch lie above it.
  int p = n;
  while (p > 0 && !(hist.at(p - 1).t_s < t_s)) {
    --p;
  }
  int i0;  // the two samples to blend
  int i1;
  if (p < n) {
    if (hist.at(p).t_s == t_s) {
      q_out = math::toEigen(hist.at(p).q_j2000_from_sensor);  // as received (| |q| - 1 | <= 1e-6)
      return true;
    }
    if (p == 0) {
      return false;  // every sample is after the epoch: no backward extrapolation
    }
    i0 = p - 1;
    i1 = p;
  } else {
    // Every sample is before the epoch: bounded linear extrapolation from the newest two.
    if (n < 2 || t_s - hist.at(n - 1).t_s > config_.max_extrapolation_s ||
        hist.at(n - 1).t_s - hist.at(n - 2).t_s < config_.min_extrapolation_base_s) {
      return false;
    }
    i0 = n - 2;
    i1 = n - 1;
    extrapolated = true;
  }
  const Sample& s0 = hist.at(i0);
  const Sample& s1 = hist.at(i1);
  const double gap = s1.t_s - s0.t_s;
  if (gap > config_.max_interpolation_gap_s) {
    extrapolated = false;
    return false;
  }
  q_out = lerp(s0.q_j2000_from_sensor, s1.q_j2000_from_sensor, (t_s - s0.t_s) / gap);
  return true;
}

bool Compensator::phaseAt(double t_s, double& u_rad, uint16_t& flags) const {
  const CoefficientTable& installed = tables_[active_];
  if (has_table_ && installed.phase_source == PhaseSource::Time) {
    u_rad = timePhase(t_s, installed.t0_gps_s, installed.omega0_rad_s);
    return true;
  }
  const double age = t_s - gps_t_s_;
  if (!have_gps_ || !(std::fabs(age) <= config_.gps_max_age_s)) {  // NaN: unavailable
    flags = static_cast<uint16_t>(flags | out_flags::kPhaseUnavailable);
    return false;
  }
  if (std::fabs(age) > config_.gps_fresh_s) {
    flags = static_cast<uint16_t>(flags | out_flags::kPhasePropagated);
  }
  u_rad = propagatePhase(gps_phase_.u_rad, gps_phase_.u_rate_rad_s, age);
  return true;
}

namespace {

void copy3(const double in[3], double out[3]) {
  out[0] = in[0];
  out[1] = in[1];
  out[2] = in[2];
}

}  // namespace

Compensator::SetPlan Compensator::emptyPlan() {
  return SetPlan{{0u, 0u, 0u, 0u}, 0, {-1, -1, -1}, -1, -1, true};  // ids from count on: unread
}

void Compensator::planSets(const CoefficientTable& table, unsigned used, unsigned pair_mask,
                           SetPlan& plan) {
  plan = emptyPlan();
  // Entry of set id in the plan, or -1 when the table lacks it.
  auto add = [&](SetId id) -> int8_t {
    const unsigned i = static_cast<unsigned>(id);
    if (!bit(table.set_mask, static_cast<int>(i)) || plan.count >= kMaxSetsPerCycle) {
      return -1;
    }
    const int k = plan.count;
    plan.id[k] = static_cast<uint8_t>(i);
    plan.count = static_cast<int8_t>(k + 1);
    return static_cast<int8_t>(k);
  };
  const int ref = static_cast<int>(table.reference);
  const int used_heads = headCount(used);
  if (used_heads == 3) {
    for (int p = 0; p < kPairCount; ++p) {
      if (bit(pair_mask, p) && p != ref) {
        plan.pair_idx[p] = add(setOf(static_cast<Pair>(p)));
        plan.calibrated = plan.calibrated && plan.pair_idx[p] >= 0;
      }
    }
    plan.mode_idx = add(SetId::ABC);  // optional residual of the fused datum
  } else if (used_heads == 2) {
    const int p = pairOf(used);
    if (p != ref) {
      plan.mode_idx = add(setOf(static_cast<Pair>(p)));
      plan.calibrated = plan.mode_idx >= 0;
    }
  } else if (used_heads == 1) {
    plan.mode_idx = add(setOf(static_cast<Head>(headOf(used))));
    plan.calibrated = plan.mode_idx >= 0;
  }
  plan.ext_idx = add(SetId::Ext);
}

void Compensator::step(double t_s, CycleOutput& out) {
  ++counters_.cycles;
  if (!std::isfinite(t_s)) {
    clearOutput(out);
    ++counters_.cycles_by_mode[0];  // no epoch: no attitude, and the time limits stay as they were
    return;
  }
  // The outputs are gathered in locals and each field of out is written once, at the end.
  uint16_t flags = 0;
  uint8_t extrapolated_mask = 0;
  // (Each set element by element: an aggregate's zero-initialisation may become a library call.)
  double iba_deviation_rad[kPairCount];
  double internal_rad[kAxisCount];
  double external_rad[kAxisCount];
  internal_rad[0] = 0.0, internal_rad[1] = 0.0, internal_rad[2] = 0.0;
  external_rad[0] = 0.0, external_rad[1] = 0.0, external_rad[2] = 0.0;

  // 1. Align every head to the epoch (not normalised: the boresight divides by |q|^2).
  Quat q_sensor[kHeadCount];
  Vec3 bore_j2000[kHeadCount];  // only the aligned heads' entries (mask) are read
  unsigned mask = 0u;
  for (int h = 0; h < kHeadCount; ++h) {
    bool extrapolated = false;
    if (configured_ && alignHead(h, t_s, q_sensor[h], extrapolated)) {
      bore_j2000[h] = math::boresightOfScaled(q_sensor[h]);
      mask |= 1u << h;
      if (extrapolated) {
        extrapolated_mask = static_cast<uint8_t>(extrapolated_mask | (1u << h));
        flags |= out_flags::kExtrapolated;
      }
    }
  }

  // 2. Pair attitudes and the inter-boresight monitor (Wang et al.'s LFE detector, Figs 1-3).
  PairAttitude pair[kPairCount];
  unsigned pair_mask = 0u;
  for (int p = 0; p < kPairCount; ++p) {
    const int h1 = static_cast<int>(kPairFirst[p]);
    const int h2 = static_cast<int>(kPairSecond[p]);
    iba_deviation_rad[p] = 0.0;
    if (bit(mask, h1) && bit(mask, h2) &&
        pairAttitude(bore_j2000[h1], bore_j2000[h2], pair_geometry_[p], pair[p])) {
      pair_mask |= 1u << p;
      iba_deviation_rad[p] = pair[p].deviation_rad;
      if (std::fabs(pair[p].deviation_rad) > config_.iba_alarm_rad) {
        flags |= out_flags::kIbaAlarm;
      }
    }
  }

  // 3. Mode: three heads fuse the pairs; two heads use their pair; one head (or a degenerate
  //    pair) the lowest available head alone.
  const int heads = headCount(mask);
  unsigned used = 0u;
  if (heads >= 2 && pair_mask != 0u) {
    used = mask;
  } else if (heads >= 1) {
    used = mask & (~mask + 1u);  // lowest set bit
  }
  const int used_heads = headCount(used);

  // 4. Table and phase. The table applies when installed, inside its window and with a phase.
  double u_rad = 0.0;
  const bool phase_ok = phaseAt(t_s, u_rad, flags);
  const CoefficientTable& installed = tables_[active_];
  const CoefficientTable* active = nullptr;  // the table applied this cycle, if any
  if (!has_table_) {
    flags |= out_flags::kNoTable;
  } else if (t_s < static_cast<double>(installed.valid_from_gps_s) ||
             !(t_s < static_cast<double>(installed.valid_until_gps_s))) {
    flags |= out_flags::kTableOutOfWindow;
  } else if (phase_ok) {
    active = &installed;
  }

  // 5. The sets this cycle needs, evaluated in one call over one set of harmonics: the plan made
  //    at installation for three heads and three pairs, otherwise made here.
  SetPlan local_plan;
  const SetPlan* plan = &abc_plan_;
  double angles_rad[kMaxSetsPerCycle][kAxisCount];
  if (active == nullptr || used == 0u) {
    local_plan = emptyPlan();
    plan = &local_plan;
  } else {
    if (used != 7u || pair_mask != 7u) {
      planSets(*active, used, pair_mask, local_plan);
      plan = &local_plan;
    }
    const DatumSet* set[kMaxSetsPerCycle];
    for (int k = 0; k < kMaxSetsPerCycle; ++k) {
      set[k] = &active->sets[plan->id[k] & (kSetCount - 1)];  // entries from count on are not read
    }
    // Harmonic 1 = (cos u, sin u): one sinCos of the time phase, or the GPS fix's phasor turned
    // to the epoch (no sinCos of u per cycle); the model's harmonics follow from it.
    double cos_u = 1.0;
    double sin_u = 0.0;
    if (active->phase_source == PhaseSource::Time) {
      math::sinCos(u_rad, sin_u, cos_u);
    } else {
      propagatePhasor(gps_phase_, t_s - gps_t_s_, cos_u, sin_u);
    }
    evaluateSetsFromPhasor(cos_u, sin_u, active->harmonics, set, plan->count, angles_rad);
  }
  const int mode_idx = plan->mode_idx;
  const int ext_idx = plan->ext_idx;
  const bool calibrated = plan->calibrated;

  // 6. Internal datum: this mode's datum onto the reference datum.
  Quat q_j2000_from_ref = Quat::Identity();
  if (used_heads == 3) {
    // internal_rad: first the sum of the pair corrections (the reference's is 0), then their mean.
    // The fused attitude up to its norm: the sign-aligned sum of the corrected pair attitudes
    // (attitude.hpp alignedSum); the rotations below are unit and the output is normalised once
    // at the end.
    Quat corrected[kPairCount];
    int n = 0;
    for (int p = 0; p < kPairCount; ++p) {
      if (!bit(pair_mask, p)) {
        continue;
      }
      corrected[n] = pair[p].q_j2000_from_pair;
      const int k = plan->pair_idx[p];
      if (k >= 0) {
        const double* a = angles_rad[k];
        corrected[n] = math::applyDatumCorrection(corrected[n], a);
        internal_rad[0] += a[0], internal_rad[1] += a[1], internal_rad[2] += a[2];
      }
      ++n;
    }
    q_j2000_from_ref = alignedSum(corrected, n);
    // Diagnostics: the fused attitude moved by the mean of the pair corrections (first order).
    const double inv_n = 1.0 / static_cast<double>(n);
    internal_rad[0] *= inv_n;
    internal_rad[1] *= inv_n;
    internal_rad[2] *= inv_n;
  } else if (used_heads == 2) {
    q_j2000_from_ref = pair[pairOf(used)].q_j2000_from_pair;
  } else if (used_heads == 1) {
    const int h = headOf(used);
    // The installation normalised as configure() checked it (the same expression, the same bits).
    const Quat q_body_from_sensor = math::toEigen(config_.q_body_from_sensor[h]).normalized();
    q_j2000_from_ref = singleHeadAttitude(math::normalised(q_sensor[h]), q_body_from_sensor);
  }
  if (mode_idx >= 0) {
    const double* a = angles_rad[mode_idx];
    q_j2000_from_ref = math::applyDatumCorrection(q_j2000_from_ref, a);
    internal_rad[0] += a[0];  // three heads: on top of the pairs' mean
    internal_rad[1] += a[1];
    internal_rad[2] += a[2];
  }

  // 7. External datum: reference -> camera; then flags.
  Quat q_j2000_from_cam = q_j2000_from_ref;
  if (used != 0u) {
    flags |= out_flags::kAttitudeValid;
    if (active != nullptr) {
      flags |= calibrated ? out_flags::kInternalCorrected : out_flags::kModeUncalibrated;
    }
    if (ext_idx >= 0) {
      q_j2000_from_cam = math::applyDatumCorrection(q_j2000_from_ref, angles_rad[ext_idx]);
      copy3(angles_rad[ext_idx], external_rad);
      flags |= out_flags::kExternalCorrected;
      if (!(wrapTwoPi(u_rad - installed.ext_cover_start_rad) < installed.ext_cover_length_rad)) {
        flags |= out_flags::kExternalOutOfCoverage;
      }
    }
    if (used_heads < 3) {
      flags |= out_flags::kDegraded;
    }
    if (used_heads == 1) {
      flags |= out_flags::kSingleHead;
    }
  }
  // Unit to the last bit on the wire, one sign (w >= 0).
  const double inv = (q_j2000_from_cam.w() < 0.0 ? -1.0 : 1.0) / q_j2000_from_cam.norm();
  q_j2000_from_cam.coeffs() *= inv;
  out.t_s = t_s;
  out.q_j2000_from_cam = math::toWire(q_j2000_from_cam);
  out.mode = static_cast<Mode>(used);
  out.flags = flags;
  out.table_id = active != nullptr ? active->table_id : 0u;
  out.phase_rad = phase_ok ? u_rad : 0.0;
  out.extrapolated_mask = extrapolated_mask;
  out.iba_valid_mask = static_cast<uint8_t>(pair_mask);
  copy3(iba_deviation_rad, out.iba_deviation_rad);
  copy3(internal_rad, out.internal_correction_rad);
  copy3(external_rad, out.external_correction_rad);

  have_epoch_ = true;
  last_epoch_s_ = t_s;
  stale_before_s_ = t_s - config_.max_sample_age_s;
  future_after_s_ = t_s + config_.max_future_s;
  ++counters_.cycles_by_mode[used & 7u];
}

// The switch: header checks, the index, the set plan (installTable's last step too).
TableStatus Compensator::activateStandby() {
  const CoefficientTable& next = standbyTable();
  if (next.harmonics > kMaxHarmonics) return TableStatus::BadHarmonicCount;
  if (static_cast<uint8_t>(next.reference) > static_cast<uint8_t>(Pair::BC)) return TableStatus::BadReference;
  if (static_cast<uint8_t>(next.phase_source) > static_cast<uint8_t>(PhaseSource::ArgumentOfLatitude)) {
    return TableStatus::BadPhaseSource;
  }
  if ((next.set_mask & setBit(setOf(next.reference))) != 0u) return TableStatus::BadSetMask;
  active_ ^= 1u;
  has_table_ = true;
  planSets(tables_[active_], 7u, 7u, abc_plan_);
  return TableStatus::Ok;
}

}  // namespace lfe

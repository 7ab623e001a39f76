#include "compensator/compensator.hpp"

#include <cmath>
#include <limits>

#include "common/hot.hpp"
#include "math/rotation.hpp"
#include "model/fourier_lanes.hpp"
#include "phase/phase.hpp"
#include "common/poison.hpp"

namespace lfe {
namespace {

constexpr double kQuatConfigTolerance = 1e-9;
constexpr double kNoLimit_s = 1e300;  // time-tag limits before the first epoch

inline bool bit(unsigned mask, int i) { return ((mask >> i) & 1u) != 0u; }

// Linear interpolation (and, for alpha > 1, extrapolation) between unit quaternions, sign-aligned,
// NOT normalised: normalised, it is nlerp, which over one sample interval (~1e-4 rad) equals slerp
// to ~1e-13 rad. Its norm is 1 - O(angle^2): the boresight takes it as it is (boresightOfScaled
// divides by |q|^2), and the single-head path normalises it (normalise below).
// On the two lanes (w, x), (y, z) of GCC vectors (lane-wise IEEE, as fsw/model): each component is
// a0 q0 + a1 q1 as in scalar code; the dot product, used for its sign only, is summed as
// (w w + y y) + (x x + z z).
typedef double Lanes2 __attribute__((vector_size(16)));
__attribute__((always_inline)) inline Lanes2 load2(const double* p) {
  Lanes2 v;
  __builtin_memcpy(&v, p, sizeof v);  // unaligned load of p[0], p[1]
  return v;
}
LFE_HOT_INLINE Quat lerp(const WireQuat& q0, const WireQuat& q1, double alpha) {
  const Lanes2 a01 = load2(&q0.w), a23 = load2(&q0.y);
  const Lanes2 b01 = load2(&q1.w), b23 = load2(&q1.y);
  const Lanes2 m = a01 * b01 + a23 * b23;
  const double dot = m[0] + m[1];
  const double a0 = 1.0 - alpha;
  const double a1 = dot < 0.0 ? -alpha : alpha;
  const Lanes2 f0 = {a0, a0}, f1 = {a1, a1};
  const Lanes2 r01 = f0 * a01 + f1 * b01, r23 = f0 * a23 + f1 * b23;
  return Quat(r01[0], r01[1], r23[0], r23[1]);
}

// q / |q| by one square root and one division.
inline Quat normalise(const Quat& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double inv = 1.0 / std::sqrt(w * w + x * x + y * y + z * z);
  return Quat(w * inv, x * inv, y * inv, z * inv);
}

// The datum set a mode or pair needs.
SetId pairSet(int pair) { return static_cast<SetId>(pair); }        // AB, AC, BC = 0, 1, 2
SetId headSet(int head) { return static_cast<SetId>(3 + head); }     // A, B, C = 3, 4, 5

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
constexpr double kMaxGpsPhaseStep_rad = 1e-3;

bool phaseContinues(const OrbitPhase& last, double dt_s, double u_rad) {
  const double d = wrapTwoPi(u_rad - propagatePhase(last.u_rad, last.u_rate_rad_s, dt_s));
  return d <= kMaxGpsPhaseStep_rad || d >= math::kTwoPi - kMaxGpsPhaseStep_rad;
}

bool isUnit(const WireQuat& q) {
  const double n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  return std::isfinite(n2) && std::fabs(n2 - 1.0) <= kQuatConfigTolerance;
}

}  // namespace

CompensatorConfig defaultCompensatorConfig() {
  CompensatorConfig c{};
  for (int h = 0; h < kHeadCount; ++h) {
    c.q_body_from_sensor[h] = WireQuat{1.0, 0.0, 0.0, 0.0};
  }
  c.max_interpolation_gap_s = 0.6;   // a 10 Hz head may drop up to five samples in a row
  c.max_extrapolation_s = 0.3;
  c.min_extrapolation_base_s = 0.05;  // half a 10 Hz period: noise gain at most 7 at 0.3 s
  c.max_sample_age_s = 2.0;
  c.max_future_s = 2.0;              // a wrong (future) time tag must not block the head
  c.gps_max_age_s = 60.0;            // u propagated at the orbit rate: ~1e-6 rad drift per minute
  c.gps_fresh_s = 1.5;
  c.iba_alarm_rad = 120.0 * kRadPerArcsec;
  return c;
}

Compensator::Compensator()
    : config_(defaultCompensatorConfig()),
      configured_(false),
      table_(),
      has_table_(false),
      tiny_sets_(0u),
      abc_plan_(emptyPlan()),
      heads_(),
      have_gps_(false),
      gps_t_s_(0.0),
      gps_phase_{0.0, 1.0, 0.0, 0.0},
      have_epoch_(false),
      last_epoch_s_(0.0),
      stale_before_s_(-kNoLimit_s),
      future_after_s_(kNoLimit_s),
      counters_() {
  for (int h = 0; h < kHeadCount; ++h) {
    q_body_from_sensor_[h] = Quat::Identity();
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
  for (int h = 0; h < kHeadCount; ++h) {
    q_body_from_sensor_[h] = q[h];
  }
  for (int p = 0; p < kPairCount; ++p) {
    pair_geometry_[p] = geometry[p];
  }
  configured_ = true;
  return ConfigStatus::Ok;
}

// Validated first, then decoded in place: no second CoefficientTable (1,688 bytes) on the stack,
// and the active table is untouched unless the image is valid (decodeTable leaves out unchanged
// on a failure, and cannot fail on an image validateTable has just accepted).
TableStatus Compensator::installTable(const uint8_t* image, size_t length) {
  TableStatus status = validateTable(image, length, nullptr);
  if (status == TableStatus::Ok) {
    status = decodeTable(image, length, table_);
    has_table_ = status == TableStatus::Ok;
    // The sets whose every evaluation takes the tiny correction path (CMP-014): known once here,
    // so that the cycle need not test the angles.
    tiny_sets_ = 0u;
    for (int i = 0; has_table_ && i < kSetCount; ++i) {
      if (bit(table_.set_mask, i) &&
          angleBoundRad(table_.sets[i], table_.harmonics) <= math::kTinyDatumAngle_rad) {
        tiny_sets_ = static_cast<uint8_t>(tiny_sets_ | (1u << i));
      }
    }
    abc_plan_ = emptyPlan();
    if (has_table_) {
      planSets(table_, tiny_sets_, 7u, 7u, abc_plan_);
    }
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
  if (reason != Reject::None) {
    ++counters_.rejected[h][static_cast<unsigned>(reason)];
    return reason;
  }
  // Stored as received (alignment hands on an unnormalised interpolation or the sample itself).
  unsigned k;  // the slot the sample goes to
  if (hist.n == static_cast<unsigned>(kHistory)) {
    k = hist.first;  // overwrite the oldest
    hist.first = (k + 1u) & (kHistory - 1u);
  } else {
    k = (hist.first + hist.n) & (kHistory - 1u);
    ++hist.n;
  }
  const Sample in{sample.t_s, sample.q_j2000_from_sensor};  // formed once, stored twice
  hist.slot[k] = in;
  hist.slot[k + kHistory] = in;
  hist.newest_t_s = sample.t_s;
  ++counters_.accepted[h];
  return Reject::None;
}

Reject Compensator::ingestGps(const GpsFix& fix) {
  Reject reason = Reject::None;
  OrbitPhase phase{0.0, 1.0, 0.0, 0.0};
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
  if (reason == Reject::None) {
    have_gps_ = true;
    gps_t_s_ = fix.t_s;
    gps_phase_ = phase;
  }
  countRejected(Source::Gps, reason);
  return reason;
}

LFE_HOT_INLINE bool Compensator::alignHead(int head, double t_s, Quat& q_out,
                                           bool& extrapolated) const {
  const HeadHistory& hist = heads_[head];
  const Sample* const s = hist.samples();
  const Sample* const end = s + hist.n;
  extrapolated = false;
  const Sample* p = end;  // first sample not before the epoch; searched from the newest, since
                          // only the few samples received after the epoch lie above it
  while (p != s && !(p[-1].t_s < t_s)) {
    --p;
  }
  const Sample* s0;  // the two samples to blend
  const Sample* s1;
  if (p != end) {
    if (p->t_s == t_s) {
      q_out = math::toEigen(p->q_j2000_from_sensor);  // as received (| |q| - 1 | <= 1e-6)
      return true;
    }
    if (p == s) {
      return false;  // every sample is after the epoch: no backward extrapolation
    }
    s0 = p - 1;
    s1 = p;
  } else {
    // Every sample is before the epoch: bounded linear extrapolation from the newest two.
    if (end - s < 2 || t_s - end[-1].t_s > config_.max_extrapolation_s ||
        end[-1].t_s - end[-2].t_s < config_.min_extrapolation_base_s) {
      return false;
    }
    s0 = end - 2;
    s1 = end - 1;
    extrapolated = true;
  }
  const double gap = s1->t_s - s0->t_s;
  if (gap > config_.max_interpolation_gap_s) {
    extrapolated = false;
    return false;
  }
  q_out = lerp(s0->q_j2000_from_sensor, s1->q_j2000_from_sensor, (t_s - s0->t_s) / gap);
  return true;
}

LFE_HOT_INLINE bool Compensator::phaseAt(double t_s, double& u_rad, uint16_t& flags) const {
  if (has_table_ && table_.phase_source == PhaseSource::Time) {
    u_rad = timePhase(t_s, table_.t0_gps_s, table_.omega0_rad_s);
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

// q turned by a set's correction: the tiny path without testing the angles when the table bounds
// them (CMP-014: the path the test would choose, so the same bits).
LFE_HOT_INLINE Quat correctBy(const Quat& q, const double angles_rad[kAxisCount], bool tiny) {
  return tiny ? math::applyTinyDatumCorrection(q, angles_rad)
              : math::applyDatumCorrection(q, angles_rad);
}

}  // namespace

Compensator::SetPlan Compensator::emptyPlan() {
  return SetPlan{{0u, 0u, 0u, 0u}, 0u, 0, {-1, -1, -1}, -1, -1, true};  // ids from count on: unread
}

void Compensator::planSets(const CoefficientTable& table, unsigned tiny_sets, unsigned used,
                           unsigned pair_mask, SetPlan& plan) {
  plan = emptyPlan();
  // Entry of set id in the plan, or -1 when the table lacks it.
  auto add = [&](SetId id) -> int8_t {
    const unsigned i = static_cast<unsigned>(id);
    if (!bit(table.set_mask, static_cast<int>(i)) || plan.count >= kMaxSetsPerCycle) {
      return -1;
    }
    const int k = plan.count;
    plan.id[k] = static_cast<uint8_t>(i);
    if (bit(tiny_sets, static_cast<int>(i))) {
      plan.tiny_mask = static_cast<uint8_t>(plan.tiny_mask | (1u << k));
    }
    plan.count = static_cast<int8_t>(k + 1);
    return static_cast<int8_t>(k);
  };
  const int ref = static_cast<int>(table.reference);
  const int used_heads = headCount(used);
  if (used_heads == 3) {
    for (int p = 0; p < kPairCount; ++p) {
      if (bit(pair_mask, p) && p != ref) {
        plan.pair_idx[p] = add(pairSet(p));
        plan.calibrated = plan.calibrated && plan.pair_idx[p] >= 0;
      }
    }
    plan.mode_idx = add(SetId::ABC);  // optional residual of the fused datum
  } else if (used_heads == 2) {
    const int p = pairOf(used);
    if (p != ref) {
      plan.mode_idx = add(pairSet(p));
      plan.calibrated = plan.mode_idx >= 0;
    }
  } else if (used_heads == 1) {
    plan.mode_idx = add(headSet(headOf(used)));
    plan.calibrated = plan.mode_idx >= 0;
  }
  plan.ext_idx = add(SetId::Ext);
}

void Compensator::step(double t_s, CycleOutput& out) {
  // Every field 0 (value initialisation), as 16-byte stores of zero rather than a string store.
  {
    typedef double Zero2 __attribute__((vector_size(16)));
    static_assert(sizeof(CycleOutput) % 8 == 0, "CycleOutput is whole 8-byte words");
    const Zero2 zero = {0.0, 0.0};
    unsigned char* const p = reinterpret_cast<unsigned char*>(&out);
    LFE_UNROLL(9)
    for (size_t i = 0; i + 16 <= sizeof(CycleOutput); i += 16) {
      __builtin_memcpy(p + i, &zero, 16);
    }
    if (sizeof(CycleOutput) % 16 != 0) {
      __builtin_memcpy(p + sizeof(CycleOutput) - 8, &zero, 8);
    }
  }
  ++counters_.cycles;
  if (!std::isfinite(t_s)) {
    ++counters_.cycles_by_mode[0];  // no epoch: no attitude, and the time limits stay as they were
    return;
  }
  out.t_s = t_s;
  uint16_t flags = 0;

  // 1. Align every head to the epoch (not normalised: the boresight divides by |q|^2).
  Quat q_sensor[kHeadCount];
  // Only the aligned heads' entries (mask) are read; zeroed so that flow analysis sees them set.
  Vec3 bore_j2000[kHeadCount] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  unsigned mask = 0u;
  LFE_UNROLL(3)
  for (int h = 0; h < kHeadCount; ++h) {
    bool extrapolated = false;
    if (configured_ && alignHead(h, t_s, q_sensor[h], extrapolated)) {
      bore_j2000[h] = math::boresightOfScaled(q_sensor[h]);
      mask |= 1u << h;
      if (extrapolated) {
        out.extrapolated_mask = static_cast<uint8_t>(out.extrapolated_mask | (1u << h));
        flags |= out_flags::kExtrapolated;
      }
    }
  }

  // 2. Pair attitudes and the inter-boresight monitor (the seed's LFE detector, Figs 1-3).
  PairAttitude pair[kPairCount];
  unsigned pair_mask = 0u;
  LFE_UNROLL(3)
  for (int p = 0; p < kPairCount; ++p) {
    const int h1 = static_cast<int>(kPairFirst[p]);
    const int h2 = static_cast<int>(kPairSecond[p]);
    if (bit(mask, h1) && bit(mask, h2) &&
        pairAttitude(bore_j2000[h1], bore_j2000[h2], pair_geometry_[p], pair[p])) {
      pair_mask |= 1u << p;
      out.iba_deviation_rad[p] = pair[p].deviation_rad;
      if (std::fabs(pair[p].deviation_rad) > config_.iba_alarm_rad) {
        flags |= out_flags::kIbaAlarm;
      }
    }
  }
  out.iba_valid_mask = static_cast<uint8_t>(pair_mask);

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
  out.mode = static_cast<Mode>(used);

  // 4. Table and phase. The table applies when installed, inside its window and with a phase.
  double u_rad = 0.0;
  const bool phase_ok = phaseAt(t_s, u_rad, flags);
  out.phase_rad = phase_ok ? u_rad : 0.0;
  const CoefficientTable* table = nullptr;
  if (!has_table_) {
    flags |= out_flags::kNoTable;
  } else if (t_s < static_cast<double>(table_.valid_from_gps_s) ||
             !(t_s < static_cast<double>(table_.valid_until_gps_s))) {
    flags |= out_flags::kTableOutOfWindow;
  } else if (phase_ok) {
    table = &table_;
    out.table_id = table_.table_id;
  }

  // 5. The sets this cycle needs, evaluated in one call over one set of harmonics: the plan made
  //    at installation for three heads and three pairs, otherwise made here.
  SetPlan local_plan;
  const SetPlan* plan = &abc_plan_;
  double angles_rad[kMaxSetsPerCycle][kAxisCount];
  if (table == nullptr || used == 0u) {
    local_plan = emptyPlan();
    plan = &local_plan;
  } else {
    if (used != 7u || pair_mask != 7u) {
      planSets(*table, tiny_sets_, used, pair_mask, local_plan);
      plan = &local_plan;
    }
    const DatumSet* set[kMaxSetsPerCycle];
    LFE_UNROLL(4)
    for (int k = 0; k < kMaxSetsPerCycle; ++k) {
      set[k] = &table->sets[plan->id[k] & (kSetCount - 1)];  // entries from count on are not read
    }
    // Harmonic 1 = (cos u, sin u): one sinCos of the time phase, or the GPS fix's phasor turned
    // to the epoch (no sinCos of u per cycle); the model's harmonics follow from it.
    double cos_u = 1.0;
    double sin_u = 0.0;
    if (table->phase_source == PhaseSource::Time) {
      math::sinCos(u_rad, sin_u, cos_u);
    } else {
      propagatePhasor(gps_phase_, t_s - gps_t_s_, cos_u, sin_u);
    }
    model_detail::evaluateSetsHot(cos_u, sin_u, table->harmonics, set, plan->count, angles_rad);
  }
  const int mode_idx = plan->mode_idx;
  const int ext_idx = plan->ext_idx;
  const bool calibrated = plan->calibrated;

  // 6. Internal datum: this mode's datum onto the reference datum.
  Quat q_j2000_from_ref = Quat::Identity();
  if (used_heads == 3) {
    double applied[3] = {0.0, 0.0, 0.0};  // sum of the pair corrections (the reference's is 0)
    // The fused attitude up to its norm: the sign-aligned sum of the corrected pair attitudes
    // (attitude.hpp alignedSum, the same terms in the same order, accumulated as they are formed
    // so that none goes through an array); the rotations below are unit and the output is
    // normalised once at the end.
    math::QuatLanes first = math::lanesOf(Quat::Identity());
    math::QuatLanes sum = first;
    int n = 0;
    LFE_UNROLL(3)
    for (int p = 0; p < kPairCount; ++p) {
      if (!bit(pair_mask, p)) {
        continue;
      }
      Quat c = pair[p].q_j2000_from_pair;
      const int k = plan->pair_idx[p];
      if (k >= 0) {
        const double* a = angles_rad[k];
        c = correctBy(c, a, bit(plan->tiny_mask, k));
        applied[0] += a[0], applied[1] += a[1], applied[2] += a[2];
      }
      const math::QuatLanes cl = math::lanesOf(c);
      if (n == 0) {
        first = cl;
        sum = cl;
      } else {
        detail::addAligned(first, cl, sum);
      }
      ++n;
    }
    q_j2000_from_ref = math::quatOf(sum);
    // Diagnostics: the fused attitude moved by the mean of the pair corrections (first order).
    const double inv_n = 1.0 / static_cast<double>(n);
    out.internal_correction_rad[0] = applied[0] * inv_n;
    out.internal_correction_rad[1] = applied[1] * inv_n;
    out.internal_correction_rad[2] = applied[2] * inv_n;
  } else if (used_heads == 2) {
    q_j2000_from_ref = pair[pairOf(used)].q_j2000_from_pair;
  } else if (used_heads == 1) {
    const int h = headOf(used);
    q_j2000_from_ref = singleHeadAttitude(normalise(q_sensor[h]), q_body_from_sensor_[h]);
  }
  if (mode_idx >= 0) {
    const double* a = angles_rad[mode_idx];
    q_j2000_from_ref = correctBy(q_j2000_from_ref, a, bit(plan->tiny_mask, mode_idx));
    out.internal_correction_rad[0] += a[0];  // three heads: on top of the pairs' mean
    out.internal_correction_rad[1] += a[1];
    out.internal_correction_rad[2] += a[2];
  }

  // 7. External datum: reference -> camera; then flags.
  Quat q_j2000_from_cam = q_j2000_from_ref;
  if (used != 0u) {
    flags |= out_flags::kAttitudeValid;
    if (table != nullptr) {
      flags |= calibrated ? out_flags::kInternalCorrected : out_flags::kModeUncalibrated;
    }
    if (ext_idx >= 0) {
      q_j2000_from_cam = correctBy(q_j2000_from_ref, angles_rad[ext_idx], bit(plan->tiny_mask, ext_idx));
      copy3(angles_rad[ext_idx], out.external_correction_rad);
      flags |= out_flags::kExternalCorrected;
      if (!(wrapTwoPi(u_rad - table_.ext_cover_start_rad) < table_.ext_cover_length_rad)) {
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
  out.q_j2000_from_cam = math::toWire(q_j2000_from_cam);
  out.flags = flags;

  have_epoch_ = true;
  last_epoch_s_ = t_s;
  stale_before_s_ = t_s - config_.max_sample_age_s;
  future_after_s_ = t_s + config_.max_future_s;
  ++counters_.cycles_by_mode[used & 7u];
}

// The uplink's bounded switch: what installTable does after its decode, without the decode. The
// tiny-set mask (CMP-014) is not recomputed here (angleBoundRad over every set would cost more
// than the switch may): 0 makes the cycle test the angles itself, which takes the same path (the
// same bits) at a few instructions more per set.
TableStatus Compensator::installDecoded(const CoefficientTable& table) {
  if (table.harmonics > kMaxHarmonics) return TableStatus::BadHarmonicCount;
  if (static_cast<uint8_t>(table.reference) > static_cast<uint8_t>(Pair::BC)) return TableStatus::BadReference;
  if (static_cast<uint8_t>(table.phase_source) > static_cast<uint8_t>(PhaseSource::ArgumentOfLatitude)) {
    return TableStatus::BadPhaseSource;
  }
  if ((table.set_mask & setBit(setOf(table.reference))) != 0u) return TableStatus::BadSetMask;
  table_ = table;
  has_table_ = true;
  tiny_sets_ = 0u;
  abc_plan_ = emptyPlan();
  planSets(table_, tiny_sets_, 7u, 7u, abc_plan_);
  return TableStatus::Ok;
}

}  // namespace lfe

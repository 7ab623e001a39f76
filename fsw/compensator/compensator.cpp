#include "compensator/compensator.hpp"

#include <cmath>

#include "math/rotation.hpp"
#include "phase/phase.hpp"
#include "common/poison.hpp"

namespace lfe {
namespace {

constexpr double kArcsecToRad = 4.84813681109535993589914102357947975956e-6;  // pi / 648000
constexpr double kQuatConfigTolerance = 1e-9;

inline bool bit(unsigned mask, int i) { return ((mask >> i) & 1u) != 0u; }

// Normalised linear interpolation (and, for alpha > 1, extrapolation) between unit quaternions.
// Over one sample interval the rotation is ~1e-4 rad, where this equals slerp to ~1e-13 rad.
Quat nlerp(const Quat& q0, const Quat& q1, double alpha) {
  const double sign = q0.coeffs().dot(q1.coeffs()) < 0.0 ? -1.0 : 1.0;
  Quat q;
  q.coeffs() = (1.0 - alpha) * q0.coeffs() + (sign * alpha) * q1.coeffs();
  q.normalize();
  return q;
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
  c.max_sample_age_s = 2.0;
  c.max_future_s = 2.0;              // a wrong (future) time tag must not block the head
  c.gps_max_age_s = 60.0;            // u propagated at the orbit rate: ~1e-6 rad drift per minute
  c.gps_fresh_s = 1.5;
  c.iba_alarm_rad = 120.0 * kArcsecToRad;
  return c;
}

Compensator::Compensator()
    : config_(defaultCompensatorConfig()),
      configured_(false),
      table_(),
      has_table_(false),
      heads_(),
      have_gps_(false),
      gps_t_s_(0.0),
      gps_u_rad_(0.0),
      gps_u_rate_rad_s_(0.0),
      have_epoch_(false),
      last_epoch_s_(0.0),
      counters_() {
  for (int h = 0; h < kHeadCount; ++h) {
    q_body_from_sensor_[h] = Quat::Identity();
  }
}

ConfigStatus Compensator::configure(const CompensatorConfig& config) {
  for (int h = 0; h < kHeadCount; ++h) {
    if (!isUnit(config.q_body_from_sensor[h])) {
      return ConfigStatus::BadQuaternion;
    }
  }
  if (!(config.max_interpolation_gap_s > 0.0) || !(config.max_extrapolation_s >= 0.0) ||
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

TableStatus Compensator::installTable(const uint8_t* image, size_t length) {
  CoefficientTable candidate;
  const TableStatus status = decodeTable(image, length, candidate);
  if (status == TableStatus::Ok) {
    table_ = candidate;
    has_table_ = true;
  }
  return status;
}

void Compensator::removeTable() { has_table_ = false; }

void Compensator::countRejected(Source source, Reject reason) {
  const int s = static_cast<int>(source) < kSourceCount ? static_cast<int>(source)
                                                        : static_cast<int>(Source::Unknown);
  const int r = static_cast<int>(reason) < kRejectCount ? static_cast<int>(reason) : 0;
  if (r == 0) {
    ++counters_.accepted[s];
  } else {
    ++counters_.rejected[s][r];
  }
}

Reject Compensator::ingestStar(const StarSample& sample) {
  const int h = static_cast<int>(sample.head);
  const Source source = h < kHeadCount ? sourceOf(sample.head) : Source::Unknown;
  Reject reason = Reject::None;
  if (h >= kHeadCount) {
    reason = Reject::WrongApid;
  } else if ((sample.status & star_status::kAttitudeValid) == 0u) {
    reason = Reject::SensorInvalid;
  } else if (heads_[h].n > 0u && !(sample.t_s > heads_[h].newest().t_s)) {
    reason = Reject::OutOfOrder;
  } else if (have_epoch_ && sample.t_s < last_epoch_s_ - config_.max_sample_age_s) {
    reason = Reject::Stale;
  } else if (have_epoch_ && sample.t_s > last_epoch_s_ + config_.max_future_s) {
    reason = Reject::OutOfRange;
  }
  if (reason == Reject::None) {
    // Stored as received: alignment normalises what it hands on (nlerp or an exact hit).
    HeadHistory& hist = heads_[h];
    if (hist.n == static_cast<unsigned>(kHistory)) {
      hist.first = (hist.first + 1u) & (kHistory - 1u);  // drop the oldest
      --hist.n;
    }
    HeadSample& slot = hist.s[(hist.first + hist.n) & (kHistory - 1u)];
    slot.t_s = sample.t_s;
    slot.q_j2000_from_sensor = math::toEigen(sample.q_j2000_from_sensor);
    ++hist.n;
  }
  countRejected(source, reason);
  return reason;
}

Reject Compensator::ingestGps(const GpsFix& fix) {
  Reject reason = Reject::None;
  double u = 0.0;
  double rate = 0.0;
  if ((fix.status & gps_status::kFixValid) == 0u) {
    reason = Reject::SensorInvalid;
  } else if (have_gps_ && !(fix.t_s > gps_t_s_)) {
    reason = Reject::OutOfOrder;
  } else if (have_epoch_ && fix.t_s < last_epoch_s_ - config_.gps_max_age_s) {
    reason = Reject::Stale;
  } else if (have_epoch_ && fix.t_s > last_epoch_s_ + config_.max_future_s) {
    reason = Reject::OutOfRange;
  } else if (!argumentOfLatitude(fix.r_ecef_m, fix.v_ecef_m_s, u, rate)) {
    reason = Reject::OutOfRange;
  }
  if (reason == Reject::None) {
    have_gps_ = true;
    gps_t_s_ = fix.t_s;
    gps_u_rad_ = u;
    gps_u_rate_rad_s_ = rate;
  }
  countRejected(Source::Gps, reason);
  return reason;
}

bool Compensator::alignHead(int head, double t_s, Quat& q_out, bool& extrapolated) const {
  const HeadHistory& hist = heads_[head];
  extrapolated = false;
  unsigned i = 0u;
  while (i < hist.n && hist.at(i).t_s < t_s) {
    ++i;
  }
  if (i < hist.n) {
    if (hist.at(i).t_s == t_s) {
      q_out = hist.at(i).q_j2000_from_sensor.normalized();
      return true;
    }
    if (i == 0u) {
      return false;  // every sample is after the epoch: no backward extrapolation
    }
    const HeadSample& s0 = hist.at(i - 1u);
    const HeadSample& s1 = hist.at(i);
    const double gap = s1.t_s - s0.t_s;
    if (gap > config_.max_interpolation_gap_s) {
      return false;
    }
    q_out = nlerp(s0.q_j2000_from_sensor, s1.q_j2000_from_sensor, (t_s - s0.t_s) / gap);
    return true;
  }
  // Every sample is before the epoch: bounded linear extrapolation from the newest two.
  if (hist.n < 2u || t_s - hist.newest().t_s > config_.max_extrapolation_s) {
    return false;
  }
  const HeadSample& s0 = hist.at(hist.n - 2u);
  const HeadSample& s1 = hist.newest();
  const double gap = s1.t_s - s0.t_s;
  if (gap > config_.max_interpolation_gap_s) {
    return false;
  }
  q_out = nlerp(s0.q_j2000_from_sensor, s1.q_j2000_from_sensor, (t_s - s0.t_s) / gap);
  extrapolated = true;
  return true;
}

bool Compensator::phaseAt(double t_s, double& u_rad, uint16_t& flags) const {
  if (has_table_ && table_.phase_source == PhaseSource::Time) {
    u_rad = timePhase(t_s, table_.t0_gps_s, table_.omega0_rad_s);
    return true;
  }
  const double age = t_s - gps_t_s_;
  if (!have_gps_ || std::fabs(age) > config_.gps_max_age_s) {
    flags = static_cast<uint16_t>(flags | out_flags::kPhaseUnavailable);
    return false;
  }
  if (std::fabs(age) > config_.gps_fresh_s) {
    flags = static_cast<uint16_t>(flags | out_flags::kPhasePropagated);
  }
  u_rad = propagatePhase(gps_u_rad_, gps_u_rate_rad_s_, age);
  return true;
}

namespace {

// The per-cycle view of the table: whether it applies, and the shared harmonics of this cycle.
struct ModelContext {
  const CoefficientTable* table;  // null: no correction this cycle
  Harmonics harmonics;
};

// TEMP until model/ has it: evaluate a set in its wire unit (arcsec), convert the three angles.
// The three axes share each harmonic's loads (one pass over n).
void evaluateSet(const DatumSet& set, const Harmonics& h, double angles_rad[3]) {
  const AxisCoefficients& yaw = set.axis[0];
  const AxisCoefficients& roll = set.axis[1];
  const AxisCoefficients& pitch = set.axis[2];
  double v0 = yaw.a0_arcsec, v1 = roll.a0_arcsec, v2 = pitch.a0_arcsec;
  for (int n = 0; n < h.m; ++n) {
    const double c = h.cos_nu[n], s = h.sin_nu[n];
    v0 += yaw.a_arcsec[n] * c + yaw.b_arcsec[n] * s;
    v1 += roll.a_arcsec[n] * c + roll.b_arcsec[n] * s;
    v2 += pitch.a_arcsec[n] * c + pitch.b_arcsec[n] * s;
  }
  angles_rad[0] = v0 * kArcsecToRad;
  angles_rad[1] = v1 * kArcsecToRad;
  angles_rad[2] = v2 * kArcsecToRad;
}

// Angles [rad] of a present set, or false (set absent: mode uncalibrated).
bool setAngles(const ModelContext& ctx, SetId id, double angles_rad[3]) {
  const unsigned idx = static_cast<unsigned>(id);
  if (ctx.table == nullptr || !bit(ctx.table->set_mask, static_cast<int>(idx))) {
    return false;
  }
  evaluateSet(ctx.table->sets[idx], ctx.harmonics, angles_rad);
  return true;
}

void copy3(const double in[3], double out[3]) {
  out[0] = in[0];
  out[1] = in[1];
  out[2] = in[2];
}

}  // namespace

void Compensator::step(double t_s, CycleOutput& out) {
  out = CycleOutput{};
  out.t_s = t_s;
  uint16_t flags = 0;

  // 1. Align every head to the epoch.
  Quat q_sensor[kHeadCount];
  Vec3 bore_j2000[kHeadCount];
  unsigned mask = 0u;
  for (int h = 0; h < kHeadCount; ++h) {
    bool extrapolated = false;
    if (configured_ && alignHead(h, t_s, q_sensor[h], extrapolated)) {
      bore_j2000[h] = math::boresightOf(q_sensor[h]);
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
  for (int p = 0; p < kPairCount; ++p) {
    const int h1 = static_cast<int>(kPairFirst[p]);
    const int h2 = static_cast<int>(kPairSecond[p]);
    if (bit(mask, h1) && bit(mask, h2) &&
        pairAttitude(bore_j2000[h1], bore_j2000[h2], pair_geometry_[p], pair[p])) {
      pair_mask |= 1u << p;
      out.iba_deviation_rad[p] = pair[p].angle_rad - pair_geometry_[p].nominal_angle_rad;
      if (std::fabs(out.iba_deviation_rad[p]) > config_.iba_alarm_rad) {
        flags |= out_flags::kIbaAlarm;
      }
    }
  }
  out.iba_valid_mask = static_cast<uint8_t>(pair_mask);

  // 3. Table and phase: one sin/cos for every model of this cycle.
  ModelContext ctx;
  ctx.table = nullptr;
  double u_rad = 0.0;
  const bool phase_ok = phaseAt(t_s, u_rad, flags);
  if (!has_table_) {
    flags |= out_flags::kNoTable;
  } else if (t_s < static_cast<double>(table_.valid_from_gps_s) ||
             !(t_s < static_cast<double>(table_.valid_until_gps_s))) {
    flags |= out_flags::kTableOutOfWindow;
  } else if (phase_ok) {
    ctx.table = &table_;
    computeHarmonics(u_rad, table_.harmonics, ctx.harmonics);
    out.table_id = table_.table_id;
  }
  out.phase_rad = phase_ok ? u_rad : 0.0;
  const int ref = has_table_ ? static_cast<int>(table_.reference) : static_cast<int>(Pair::BC);

  // 4. Mode and the attitude of the reference datum.
  Quat q_j2000_from_ref = Quat::Identity();
  bool calibrated = true;
  double angles[3] = {0.0, 0.0, 0.0};
  const int heads = headCount(mask);
  unsigned used = 0u;
  if (heads == 3 && pair_mask != 0u) {
    Quat corrected[kPairCount];
    int n = 0;
    for (int p = 0; p < kPairCount; ++p) {
      if (!bit(pair_mask, p)) {
        continue;
      }
      corrected[n] = pair[p].q_j2000_from_pair;
      if (p != ref) {
        if (setAngles(ctx, pairSet(p), angles)) {
          corrected[n] = math::applyDatumCorrection(corrected[n], angles);
        } else {
          calibrated = false;
        }
      }
      ++n;
    }
    q_j2000_from_ref = fuseAttitudes(corrected, n);
    if (setAngles(ctx, SetId::ABC, angles)) {  // optional residual of the fused datum
      q_j2000_from_ref = math::applyDatumCorrection(q_j2000_from_ref, angles);
      copy3(angles, out.internal_correction_rad);
    }
    used = mask;
  } else if (heads == 2 && pair_mask != 0u) {
    const int p = pairOf(mask);
    q_j2000_from_ref = pair[p].q_j2000_from_pair;
    if (p != ref) {
      if (setAngles(ctx, pairSet(p), angles)) {
        q_j2000_from_ref = math::applyDatumCorrection(q_j2000_from_ref, angles);
        copy3(angles, out.internal_correction_rad);
      } else {
        calibrated = false;
      }
    }
    used = mask;
  } else if (heads >= 1) {
    // One head, or a degenerate pair: the lowest available head alone.
    const int h = headOf(mask & (~mask + 1u));
    q_j2000_from_ref = singleHeadAttitude(q_sensor[h], q_body_from_sensor_[h]);
    if (setAngles(ctx, headSet(h), angles)) {
      q_j2000_from_ref = math::applyDatumCorrection(q_j2000_from_ref, angles);
      copy3(angles, out.internal_correction_rad);
    } else {
      calibrated = false;
    }
    used = 1u << h;
  }
  out.mode = static_cast<Mode>(used);

  // 5. External datum: reference -> camera.
  Quat q_j2000_from_cam = q_j2000_from_ref;
  if (used != 0u) {
    flags |= out_flags::kAttitudeValid;
    if (ctx.table != nullptr) {
      if (calibrated) {
        flags |= out_flags::kInternalCorrected;
      } else {
        flags |= out_flags::kModeUncalibrated;
      }
      if (setAngles(ctx, SetId::Ext, angles)) {
        q_j2000_from_cam = math::applyDatumCorrection(q_j2000_from_ref, angles);
        copy3(angles, out.external_correction_rad);
        flags |= out_flags::kExternalCorrected;
        if (!(wrapTwoPi(u_rad - table_.ext_cover_start_rad) < table_.ext_cover_length_rad)) {
          flags |= out_flags::kExternalOutOfCoverage;
        }
      }
    }
    const int used_heads = headCount(used);
    if (used_heads < 3) {
      flags |= out_flags::kDegraded;
    }
    if (used_heads == 1) {
      flags |= out_flags::kSingleHead;
    }
  }
  if (q_j2000_from_cam.w() < 0.0) {
    q_j2000_from_cam.coeffs() = -q_j2000_from_cam.coeffs();  // one sign on the wire: w >= 0
  }
  out.q_j2000_from_cam = math::toWire(q_j2000_from_cam);
  out.flags = flags;

  have_epoch_ = true;
  last_epoch_s_ = t_s;
  ++counters_.cycles;
  ++counters_.cycles_by_mode[used & 7u];
}

}  // namespace lfe

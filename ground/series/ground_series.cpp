#include "series/ground_series.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "attitude/attitude.hpp"
#include "codec/packets.hpp"
#include "codec/space_packet.hpp"
#include "replay/replay.hpp"
#include "math/rotation.hpp"
#include "math/trig.hpp"
#include "phase/phase.hpp"

namespace lfe::sim {
namespace {

constexpr double kTwoPi = 2.0 * math::kPi;

struct TimedQuat {
  double t_s;
  Quat q;
};

struct PhaseFix {
  double t_s;
  double u_rad;
  double rate_rad_s;
};

// The board's source attribution of a refused star-bus packet: the head its APID names.
Source starSource(const uint8_t* buf, size_t len) {
  hal::PacketInfo info{};
  const bool named = hal::peekPacket(buf, len, info) && info.apid >= hal::kApidStarA &&
                     info.apid <= hal::kApidStarC;
  return named ? static_cast<Source>(info.apid - hal::kApidStarA) : Source::Unknown;
}

// Aligns the accepted samples of the heads and the GPS phase to the epochs, in time order.
class Aligner {
 public:
  Aligner(const Mission& m, double rate_hz, const std::function<void(const GroundEpoch&)>& on_epoch,
          GroundSeriesSummary& sum)
      : m_(m), rate_(rate_hz), on_epoch_(on_epoch), sum_(sum) {
    Vec3 b_body[kHeadCount];
    for (int h = 0; h < kHeadCount; ++h) {
      q_body_from_sensor_[h] = math::toEigen(m.compensator.q_body_from_sensor[h]).normalized();
      b_body[h] = math::boresightOf(q_body_from_sensor_[h]);
    }
    for (int p = 0; p < kPairCount; ++p) {
      // Compensator::configure has refused a degenerate installation before this runs.
      makePairGeometry(b_body[static_cast<int>(kPairFirst[p])], b_body[static_cast<int>(kPairSecond[p])],
                       geometry_[p]);
    }
  }

  void addStar(int head, double t_s, const WireQuat& q) {
    heads_[head].push_back({t_s, math::toEigen(q)});
    latest_s_ = std::max(latest_s_, t_s);
  }

  void addGps(const GpsFix& fix) {
    double u = 0.0, rate = 0.0;
    if (argumentOfLatitude(fix.r_ecef_m, fix.v_ecef_m_s, u, rate)) {  // the board accepted it: true
      gps_.push_back({fix.t_s, u, rate});
      rate_sum_ += rate;
      ++rate_count_;
    }
  }

  // Every epoch up to t_s whose inputs have all arrived: the caller has delivered everything
  // time-tagged up to t_s + lag(). Epochs wait for the newest sample (so that the next file of a
  // contiguous recording still brackets them); finish() takes the rest.
  void processUpTo(double t_s) { run(std::min(t_s, latest_s_ - lag())); }
  void finish() { run(latest_s_); }

  double lag() const { return std::max(m_.compensator.max_interpolation_gap_s, m_.replay_lag_s) + 1e-3; }
  double meanRate() const { return rate_count_ ? rate_sum_ / static_cast<double>(rate_count_) : 0.0; }

 private:
  void run(double t_end) {
    for (;;) {
      if (!started_) {
        double t_min = INFINITY;
        for (const auto& h : heads_) t_min = h.empty() ? t_min : std::min(t_min, h.front().t_s);
        if (!std::isfinite(t_min)) return;
        k_ = std::ceil(t_min * rate_);
        started_ = true;
      }
      const double t = k_ / rate_;
      if (t > t_end) return;
      bool any = false;
      double t_next = INFINITY;  // the first sample at or after t of any head
      for (auto& h : heads_) {
        while (h.size() >= 2 && h[1].t_s <= t) h.pop_front();
        if (h.empty()) continue;
        any = any || h.front().t_s == t ||
              (h.front().t_s < t && h.size() >= 2 && h[1].t_s - h.front().t_s <= m_.compensator.max_interpolation_gap_s);
        t_next = std::min(t_next, h.front().t_s >= t ? h.front().t_s : (h.size() >= 2 ? h[1].t_s : INFINITY));
      }
      if (!any) {  // no head usable at t: jump to the next sample (across gaps, outages)
        if (!std::isfinite(t_next)) return;
        k_ = std::max(k_ + 1.0, std::ceil(t_next * rate_));
        continue;
      }
      evaluate(t);
      k_ += 1.0;
    }
  }

  bool alignHead(int head, double t, Quat& q) {
    std::deque<TimedQuat>& h = heads_[head];
    while (h.size() >= 2 && h[1].t_s <= t) h.pop_front();
    if (h.empty() || h.front().t_s > t) return false;
    if (h.front().t_s == t) {
      q = h.front().q.normalized();
      return true;
    }
    if (h.size() < 2 || h[1].t_s - h.front().t_s > m_.compensator.max_interpolation_gap_s) return false;
    const double alpha = (t - h.front().t_s) / (h[1].t_s - h.front().t_s);
    q = h.front().q.normalized().slerp(alpha, h[1].q.normalized());
    return true;
  }

  // The board's phase in replay: the newest fix received by the epoch, propagated to it.
  bool phaseAt(double t, double& u) {
    const double received_by = t + m_.replay_lag_s;
    while (gps_.size() >= 2 && gps_[1].t_s <= received_by) gps_.pop_front();
    if (gps_.empty() || gps_.front().t_s > received_by) return false;
    const PhaseFix& f = gps_.front();
    if (!(std::fabs(t - f.t_s) <= m_.compensator.gps_max_age_s)) return false;
    u = propagatePhase(f.u_rad, f.rate_rad_s, t - f.t_s);
    // Revolutions: unwrap against the previous phased epoch, its rate bridging any gap.
    if (have_phase_) {
      const double predicted = prev_u_ + f.rate_rad_s * (t - prev_t_);
      revolutions_ += static_cast<int64_t>(std::floor((predicted - u) / kTwoPi + 0.5));
    } else {
      u_first_ = u;
    }
    have_phase_ = true;
    prev_u_ = u;
    prev_t_ = t;
    return true;
  }

  void evaluate(double t) {
    GroundEpoch e{};
    e.t_s = t;
    Vec3 bore[kHeadCount];
    for (int h = 0; h < kHeadCount; ++h) {
      if (alignHead(h, t, e.q_j2000_from_sensor[h])) {
        e.head_mask |= 1u << h;
        bore[h] = math::boresightOf(e.q_j2000_from_sensor[h]);
        e.q_j2000_from_datum[3 + h] = singleHeadAttitude(e.q_j2000_from_sensor[h], q_body_from_sensor_[h]);
        e.datum_mask |= 1u << (3 + h);
      }
    }
    if (e.head_mask == 0u) return;
    for (int p = 0; p < kPairCount; ++p) {
      const int h1 = static_cast<int>(kPairFirst[p]), h2 = static_cast<int>(kPairSecond[p]);
      PairAttitude pa;
      if (((e.head_mask >> h1) & 1u) && ((e.head_mask >> h2) & 1u) &&
          pairAttitude(bore[h1], bore[h2], geometry_[p], pa)) {
        e.q_j2000_from_datum[p] = pa.q_j2000_from_pair;
        e.iba_deviation_rad[p] = pa.deviation_rad;
        e.datum_mask |= 1u << p;
      }
    }
    double u = 0.0;
    e.phase_valid = phaseAt(t, u);
    e.u_rad = e.phase_valid ? u : 0.0;
    // Whole revolutions since the first phased epoch, counted from its u: every whole orbit index
    // covers every phase once.
    if (e.phase_valid) e.orbit = static_cast<int64_t>(std::floor((u + kTwoPi * revolutions_ - u_first_) / kTwoPi));
    if (sum_.epochs == 0) sum_.t_first_s = t;
    sum_.t_last_s = t;
    ++sum_.epochs;
    ++sum_.epochs_by_heads[e.head_mask & 7u];
    if (!e.phase_valid) ++sum_.epochs_without_phase;
    on_epoch_(e);
  }

  const Mission& m_;
  const double rate_;
  const std::function<void(const GroundEpoch&)>& on_epoch_;
  GroundSeriesSummary& sum_;
  Quat q_body_from_sensor_[kHeadCount];
  PairGeometry geometry_[kPairCount];
  std::deque<TimedQuat> heads_[kHeadCount];
  std::deque<PhaseFix> gps_;
  bool started_ = false;
  double k_ = 0.0;
  bool have_phase_ = false;
  double prev_u_ = 0.0, prev_t_ = 0.0, u_first_ = 0.0;
  int64_t revolutions_ = 0;
  double latest_s_ = -INFINITY;  // newest accepted star sample
  double rate_sum_ = 0.0;
  uint64_t rate_count_ = 0;
};

void addStats(hal::host::StreamStats& a, const hal::host::StreamStats& b) {
  a.packets_read += b.packets_read;
  a.packets_to_star_port += b.packets_to_star_port;
  a.packets_to_gps_port += b.packets_to_gps_port;
  a.bytes_read += b.bytes_read;
  a.bytes_framed += b.bytes_framed;
  a.bytes_skipped += b.bytes_skipped;
  a.truncated_tail += b.truncated_tail;
}

}  // namespace

bool datumConversion(const GroundEpoch& e, SetId mode, Pair reference, double angles_rad[3]) {
  const unsigned m = static_cast<unsigned>(mode), r = static_cast<unsigned>(reference);
  if (m >= static_cast<unsigned>(kModeSetCount) || m == r || !((e.datum_mask >> m) & 1u) ||
      !((e.datum_mask >> r) & 1u)) {
    return false;
  }
  const Quat q_ref_from_mode = e.q_j2000_from_datum[r].conjugate() * e.q_j2000_from_datum[m];
  math::datumAngles(q_ref_from_mode.toRotationMatrix(), angles_rad);
  return true;
}

uint64_t GroundSeriesSummary::accepted() const {
  uint64_t n = 0;
  for (int s = 0; s < kSourceCount; ++s) n += counters.accepted[s];
  return n;
}

uint64_t GroundSeriesSummary::rejected() const {
  uint64_t n = 0;
  for (int s = 0; s < kSourceCount; ++s) {
    for (int r = 1; r < kRejectCount; ++r) n += counters.rejected[s][r];
  }
  return n;
}

GroundSeriesSummary readGroundSeries(const GroundSeriesOptions& opt,
                                     const std::function<void(const GroundEpoch&)>& on_epoch) {
  if (!(opt.rate_hz > 0.0) || !(opt.rate_hz <= 100.0)) {
    throw std::runtime_error("epoch rate must be in (0, 100] Hz");
  }
  if (opt.telemetry_paths.empty()) throw std::runtime_error("no telemetry file given");
  // The board's input checks and counters: a compensator fed as in replay and stepped (without a
  // table) once per horizon step, so that its time windows (stale, future) apply as on board: a
  // single wrong far-future time tag is refused instead of blocking its head.
  Compensator checks;
  if (checks.configure(opt.mission.compensator) != ConfigStatus::Ok) {
    throw std::runtime_error("mission configuration refused by the compensator");
  }
  struct Input {
    std::unique_ptr<hal::host::RecordedStream> stream;
    std::string path;
    double t_first;
  };
  std::vector<Input> inputs;
  uint64_t total_bytes = 0;
  for (const std::string& path : opt.telemetry_paths) {
    Input in{std::make_unique<hal::host::RecordedStream>(), path, 0.0};
    std::string err;
    if (!in.stream->open(path, err)) throw std::runtime_error(err);
    if (!in.stream->firstTime(in.t_first)) {
      throw std::runtime_error("'" + path + "' holds no time-tagged packet");
    }
    total_bytes += in.stream->fileBytes();
    inputs.push_back(std::move(in));
  }
  std::stable_sort(inputs.begin(), inputs.end(),
                   [](const Input& a, const Input& b) { return a.t_first < b.t_first; });

  GroundSeriesSummary sum;
  Aligner aligner(opt.mission, opt.rate_hz, on_epoch, sum);
  const double lag = aligner.lag();
  // Horizon step: packets are read about a second at a time; shorter when the board's sample-age
  // window is short, so that a step's packets are never stale at the step's cycle.
  const double kStepS = std::min(1.0, 0.5 * (opt.mission.replay_lag_s + opt.mission.compensator.max_sample_age_s));
  uint8_t buf[hal::host::RecordedStream::kMaxPacketBytes];
  uint64_t bytes_done = 0;
  double next_progress = 0.01;
  double last_step = -INFINITY;
  CycleOutput cycle{};
  for (Input& in : inputs) {
    sum.files.push_back(in.path);
    hal::host::RecordedStream& s = *in.stream;
    double horizon = std::max(in.t_first, last_step + opt.mission.replay_lag_s + 1e-3);
    while (!s.exhausted()) {
      // The board's cycle before these packets arrive: its epoch lags the horizon as in replay.
      last_step = horizon - opt.mission.replay_lag_s;
      checks.step(last_step, cycle);
      s.setHorizon(horizon);
      size_t len = 0;
      while (s.popGps(buf, sizeof buf, len) == hal::PortStatus::Ok) {
        GpsFix fix{};
        const Reject r = hal::decodeGpsFix(buf, len, fix);
        if (r != Reject::None) {
          checks.countRejected(Source::Gps, r);
        } else if (checks.ingestGps(fix) == Reject::None) {
          aligner.addGps(fix);
        }
      }
      while (s.popStar(buf, sizeof buf, len) == hal::PortStatus::Ok) {
        StarSample sample{};
        const Reject r = hal::decodeStarSample(buf, len, sample);
        if (r != Reject::None) {
          checks.countRejected(starSource(buf, len), r);
        } else if (checks.ingestStar(sample) == Reject::None) {
          aligner.addStar(static_cast<int>(sample.head), sample.t_s, sample.q_j2000_from_sensor);
        }
      }
      aligner.processUpTo(horizon - lag);
      if (opt.progress && total_bytes > 0) {
        const double frac = static_cast<double>(bytes_done + s.stats().bytes_read) / static_cast<double>(total_bytes);
        if (frac >= next_progress) {
          opt.progress(frac);
          next_progress = frac + 0.01;
        }
      }
      double t_next = 0.0;
      horizon = s.nextTime(t_next) && t_next > horizon + kStepS ? t_next : horizon + kStepS;
    }
    bytes_done += s.stats().bytes_read;
    addStats(sum.stream, s.stats());
  }
  aligner.finish();
  sum.counters = checks.counters();
  sum.mean_u_rate_rad_s = aligner.meanRate();
  return sum;
}

std::string formatPacketSummary(const GroundSeriesSummary& s) {
  std::ostringstream o;
  o << "files: " << s.files.size() << " (in time order:";
  for (const std::string& f : s.files) o << " " << f;
  o << ")\n" << formatPacketAccounting(s.counters, s.stream.packets_read, s.stream) << "\n";
  o << "epochs with a head: " << s.epochs << ", without phase " << s.epochs_without_phase << "; by heads:";
  const char* names[8] = {"none", "A", "B", "AB", "C", "AC", "BC", "ABC"};
  for (int m = 1; m < 8; ++m) {
    if (s.epochs_by_heads[m]) o << " " << names[m] << "=" << s.epochs_by_heads[m];
  }
  o << "\n";
  return o.str();
}

}  // namespace lfe::sim

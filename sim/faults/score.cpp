// Fault campaign: streams, scoring, accounting and the verdict (campaign.hpp, docs/design/faults.md).
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <unordered_map>

#include "codec/space_packet.hpp"
#include "replay/replay.hpp"
#include "faults/campaign.hpp"
#include "math/rotation.hpp"

namespace lfe::sim::faults {
namespace {

constexpr double kArcsecPerRad = 648000.0 / M_PI;

int64_t epochKey(double t_s, double period_s) { return std::llround(t_s / period_s); }

double errorArcsec(const WireQuat& a, const WireQuat& b) {
  return math::toEigen(a).angularDistance(math::toEigen(b)) * kArcsecPerRad;
}

bool valid(const CycleOutput& o) { return (o.flags & out_flags::kAttitudeValid) != 0u; }

}  // namespace

std::vector<std::string> flagNames(uint16_t mask) {
  std::vector<std::string> names;
  for (int b = 0; b < 16; ++b) {
    if ((mask >> b) & 1u) names.emplace_back(flagName(b));
  }
  return names;
}

std::vector<Packet> splitPackets(const std::vector<uint8_t>& s, const std::string& what) {
  std::vector<Packet> out;
  size_t at = 0;
  while (at < s.size()) {
    hal::PacketInfo info{};
    if (!hal::peekPacket(s.data() + at, s.size() - at, info) || info.total_bytes > s.size() - at) {
      throw std::runtime_error(what + ": no whole CCSDS packet at octet " + std::to_string(at));
    }
    Packet p;
    p.bytes.assign(s.begin() + static_cast<std::ptrdiff_t>(at),
                   s.begin() + static_cast<std::ptrdiff_t>(at + info.total_bytes));
    p.apid = info.apid;
    p.t_s = info.has_time ? info.t_s : 0.0;
    p.arrival_s = p.t_s;
    out.push_back(std::move(p));
    at += info.total_bytes;
  }
  return out;
}

std::vector<uint8_t> joinPackets(const std::vector<Packet>& packets) {
  std::vector<uint8_t> out;
  for (const Packet& p : packets) out.insert(out.end(), p.bytes.begin(), p.bytes.end());
  return out;
}

Score scoreOutputs(const std::vector<CycleOutput>& nominal, const std::vector<CycleOutput>& faulted,
                   const ScoreOptions& o) {
  Score s;
  s.reference_cycles = nominal.size();
  s.cycles = faulted.size();
  std::unordered_map<int64_t, const CycleOutput*> run;  // a later output of an epoch replaces an earlier one
  for (const CycleOutput& f : faulted) run[epochKey(f.t_s, o.period_s)] = &f;
  std::unordered_map<int64_t, const CycleOutput*> ref;
  for (const CycleOutput& n : nominal) {
    const int64_t key = epochKey(n.t_s, o.period_s);
    ref[key] = &n;
    if (run.find(key) == run.end()) ++s.missing_cycles;
  }

  // Every faulted output against the nominal at its epoch (FLT-003).
  for (const auto& [key, f] : run) {
    const auto it = ref.find(key);
    const bool excused = (f->flags & o.excusing_flags) != 0u;
    if (!valid(*f)) {
      ++s.no_output_cycles;
      continue;
    }
    if (excused) ++s.flagged_cycles;
    if (it == ref.end() || !valid(*it->second)) {
      if (!excused) ++s.unreferenced_cycles;  // cannot be judged: only a flag makes it acceptable
      continue;
    }
    const double e = errorArcsec(f->q_j2000_from_cam, it->second->q_j2000_from_cam);
    if (e > s.max_error_arcsec) s.max_error_arcsec = e;
    if (e > o.threshold_arcsec) ++s.over_threshold_cycles;
    if (!excused) {
      if (e > s.max_unflagged_error_arcsec) {
        s.max_unflagged_error_arcsec = e;
        s.worst_unflagged_t_s = f->t_s;
      }
      if (e > o.threshold_arcsec) ++s.over_threshold_unflagged_cycles;
    }
  }

  // Recovery (FLT-004): the last nominal epoch at or after the fault's end whose faulted output is
  // not "good"; recovered when that is not the last epoch of the nominal run.
  bool any_after = false;
  double last_bad_t = o.fault_end_s - o.period_s;  // none: recovered at the fault's end
  double last_t = o.fault_end_s;
  for (const CycleOutput& n : nominal) {
    if (n.t_s < o.fault_start_s) continue;  // before the fault every cycle is judged by FLT-003 only
    const auto it = run.find(epochKey(n.t_s, o.period_s));
    bool good = it != run.end();
    if (good) {
      const CycleOutput& f = *it->second;
      good = valid(f) == valid(n) && (f.flags & kWarningFlags & ~n.flags) == 0u &&
             (!valid(f) || errorArcsec(f.q_j2000_from_cam, n.q_j2000_from_cam) <= o.threshold_arcsec);
    }
    if (n.t_s >= o.fault_end_s) {
      any_after = true;
      if (n.t_s > last_t) last_t = n.t_s;
    }
    if (!good && n.t_s > last_bad_t) last_bad_t = n.t_s;
  }
  s.recovered = any_after && last_bad_t < last_t;
  const double t_rec = last_bad_t + o.period_s;
  // In GPS seconds (~1.4e9) a double resolves 0.24 us: rounded to the microsecond.
  s.recovery_s = t_rec > o.fault_end_s ? std::round((t_rec - o.fault_end_s) * 1e6) / 1e6 : 0.0;
  s.recovery_cycles = static_cast<uint64_t>(std::llround(s.recovery_s / o.period_s));
  return s;
}

std::string checkAccounting(const Accounting& a, size_t framing_bytes) {
  char why[256];
  if (a.accepted + a.rejected_total != a.received) {
    std::snprintf(why, sizeof why, "board: accepted %llu + rejected %llu != received %llu",
                  static_cast<unsigned long long>(a.accepted), static_cast<unsigned long long>(a.rejected_total),
                  static_cast<unsigned long long>(a.received));
    return why;
  }
  if (a.bytes_read != a.bytes_framed + a.bytes_skipped) {
    std::snprintf(why, sizeof why, "stream: bytes read %llu != framed %llu + skipped %llu",
                  static_cast<unsigned long long>(a.bytes_read), static_cast<unsigned long long>(a.bytes_framed),
                  static_cast<unsigned long long>(a.bytes_skipped));
    return why;
  }
  if (a.received + a.lost_in_framing != a.injected) {
    std::snprintf(why, sizeof why, "link: received %llu + lost in framing %llu != injected %llu",
                  static_cast<unsigned long long>(a.received), static_cast<unsigned long long>(a.lost_in_framing),
                  static_cast<unsigned long long>(a.injected));
    return why;
  }
  const uint64_t expected_skipped = framing_bytes > 0 ? a.lost_in_framing * framing_bytes : 0u;
  if ((framing_bytes == 0 && a.lost_in_framing != 0) || a.bytes_skipped != expected_skipped) {
    std::snprintf(why, sizeof why, "link: %llu packets lost in framing with %llu octets skipped (allowed: whole %zu-octet packets)",
                  static_cast<unsigned long long>(a.lost_in_framing), static_cast<unsigned long long>(a.bytes_skipped),
                  framing_bytes);
    return why;
  }
  return "";
}

void judge(CaseResult& r, size_t framing_bytes) {
  if (r.signal != 0) r.failures.push_back("crashed (signal " + std::to_string(r.signal) + ")");
  if (r.signal == 0) {
    const std::string acc = checkAccounting(r.packets, framing_bytes);
    if (!acc.empty()) r.failures.push_back("packet accounting: " + acc);
    if (r.tc_received != r.tc_injected || r.tc_acks != r.tc_received) {
      r.failures.push_back("TC accounting: injected " + std::to_string(r.tc_injected) + ", received " +
                           std::to_string(r.tc_received) + ", acknowledged " + std::to_string(r.tc_acks));
    }
    if (r.score.over_threshold_unflagged_cycles > 0) {
      char m[200];
      std::snprintf(m, sizeof m, "%llu outputs more than 1\" off the nominal without a flag (max %.3f\" at t=%.1f)",
                    static_cast<unsigned long long>(r.score.over_threshold_unflagged_cycles),
                    r.score.max_unflagged_error_arcsec, r.score.worst_unflagged_t_s);
      r.failures.push_back(m);
    }
    if (r.score.unreferenced_cycles > 0) {
      r.failures.push_back(std::to_string(r.score.unreferenced_cycles) +
                           " unflagged outputs at epochs without a nominal output");
    }
    if (!r.score.recovered) {
      r.failures.push_back("not recovered by the end of the recording");
    } else if (r.score.recovery_s > r.max_recovery_s + 1e-9) {
      char m[160];
      std::snprintf(m, sizeof m, "recovery %.1f s, more than the case's bound %.1f s", r.score.recovery_s,
                    r.max_recovery_s);
      r.failures.push_back(m);
    }
    for (const Expectation& e : r.expectations) {
      if (!e.ok) {
        char m[240];
        std::snprintf(m, sizeof m, "expected %s = %.10g, got %.10g", e.what.c_str(), e.expected, e.actual);
        r.failures.push_back(m);
      }
    }
  }
  r.passed = r.failures.empty();
}

nlohmann::json toJson(const CaseResult& r) {
  nlohmann::json rej = nlohmann::json::object();
  for (const auto& [k, v] : r.packets.rejected) rej[k] = v;
  nlohmann::json exp = nlohmann::json::array();
  for (const Expectation& e : r.expectations) {
    exp.push_back({{"what", e.what}, {"expected", e.expected}, {"actual", e.actual}, {"ok", e.ok}});
  }
  const Score& s = r.score;
  nlohmann::json j = {
      {"name", r.name},
      {"requirement", r.requirement},
      {"description", r.description},
      {"passed", r.passed},
      {"failures", r.failures},
      {"fault_window_s", {r.fault_start_rel_s, r.fault_end_rel_s}},
      {"excusing_flags", r.excusing_flags},
      {"boots", r.boots},
      {"received", r.packets.injected},
      {"delivered_to_board", r.packets.received},
      {"accepted", r.packets.accepted},
      {"rejected_total", r.packets.rejected_total},
      {"rejected", rej},
      {"lost_in_framing", r.packets.lost_in_framing},
      {"stream_bytes", {{"read", r.packets.bytes_read}, {"framed", r.packets.bytes_framed}, {"skipped", r.packets.bytes_skipped}}},
      {"tc", {{"injected", r.tc_injected}, {"received", r.tc_received}, {"acknowledged", r.tc_acks},
              {"acks_by_reason", r.acks_by_reason}, {"events", r.events}}},
      {"table_ids", r.table_ids},
      {"cycles", s.cycles},
      {"reference_cycles", s.reference_cycles},
      {"missing_cycles", s.missing_cycles},
      {"no_output_cycles", s.no_output_cycles},
      {"flagged_cycles", s.flagged_cycles},
      {"over_1as_cycles", s.over_threshold_cycles},
      {"over_1as_unflagged_cycles", s.over_threshold_unflagged_cycles},
      {"unreferenced_cycles", s.unreferenced_cycles},
      {"max_error_arcsec", s.max_error_arcsec},
      {"max_unflagged_error_arcsec", s.max_unflagged_error_arcsec},
      {"recovered", s.recovered},
      {"recovery_s", s.recovered ? nlohmann::json(s.recovery_s) : nlohmann::json(nullptr)},
      {"recovery_cycles", s.recovery_cycles},
      {"max_recovery_s", r.max_recovery_s},
      {"expectations", exp},
      {"wall_s", r.wall_s},
  };
  if (r.signal != 0) j["signal"] = r.signal;
  return j;
}

CaseResult caseFromJson(const nlohmann::json& j) {
  CaseResult r;
  r.name = j.at("name").get<std::string>();
  r.requirement = j.at("requirement").get<std::string>();
  r.description = j.at("description").get<std::string>();
  r.passed = j.at("passed").get<bool>();
  r.failures = j.at("failures").get<std::vector<std::string>>();
  r.fault_start_rel_s = j.at("fault_window_s").at(0).get<double>();
  r.fault_end_rel_s = j.at("fault_window_s").at(1).get<double>();
  r.excusing_flags = j.at("excusing_flags").get<std::vector<std::string>>();
  r.boots = j.at("boots").get<uint64_t>();
  r.packets.injected = j.at("received").get<uint64_t>();
  r.packets.received = j.at("delivered_to_board").get<uint64_t>();
  r.packets.accepted = j.at("accepted").get<uint64_t>();
  r.packets.rejected_total = j.at("rejected_total").get<uint64_t>();
  r.packets.rejected = j.at("rejected").get<std::map<std::string, uint64_t>>();
  r.packets.lost_in_framing = j.at("lost_in_framing").get<uint64_t>();
  r.packets.bytes_read = j.at("stream_bytes").at("read").get<uint64_t>();
  r.packets.bytes_framed = j.at("stream_bytes").at("framed").get<uint64_t>();
  r.packets.bytes_skipped = j.at("stream_bytes").at("skipped").get<uint64_t>();
  const auto& tc = j.at("tc");
  r.tc_injected = tc.at("injected").get<uint64_t>();
  r.tc_received = tc.at("received").get<uint64_t>();
  r.tc_acks = tc.at("acknowledged").get<uint64_t>();
  r.acks_by_reason = tc.at("acks_by_reason").get<std::map<std::string, uint64_t>>();
  r.events = tc.at("events").get<std::map<std::string, uint64_t>>();
  r.table_ids = j.at("table_ids").get<std::vector<uint16_t>>();
  Score& s = r.score;
  s.cycles = j.at("cycles").get<uint64_t>();
  s.reference_cycles = j.at("reference_cycles").get<uint64_t>();
  s.missing_cycles = j.at("missing_cycles").get<uint64_t>();
  s.no_output_cycles = j.at("no_output_cycles").get<uint64_t>();
  s.flagged_cycles = j.at("flagged_cycles").get<uint64_t>();
  s.over_threshold_cycles = j.at("over_1as_cycles").get<uint64_t>();
  s.over_threshold_unflagged_cycles = j.at("over_1as_unflagged_cycles").get<uint64_t>();
  s.unreferenced_cycles = j.at("unreferenced_cycles").get<uint64_t>();
  s.max_error_arcsec = j.at("max_error_arcsec").get<double>();
  s.max_unflagged_error_arcsec = j.at("max_unflagged_error_arcsec").get<double>();
  s.recovered = j.at("recovered").get<bool>();
  s.recovery_s = j.at("recovery_s").is_null() ? 0.0 : j.at("recovery_s").get<double>();
  s.recovery_cycles = j.at("recovery_cycles").get<uint64_t>();
  r.max_recovery_s = j.at("max_recovery_s").get<double>();
  for (const auto& e : j.at("expectations")) {
    r.expectations.push_back(Expectation{e.at("what").get<std::string>(), e.at("expected").get<double>(),
                                         e.at("actual").get<double>(), e.at("ok").get<bool>()});
  }
  r.wall_s = j.at("wall_s").get<double>();
  if (j.contains("signal")) r.signal = j.at("signal").get<int>();
  return r;
}

bool CampaignReport::allPassed() const {
  for (const CaseResult& c : cases) {
    if (!c.passed) return false;
  }
  return !cases.empty();
}

std::string formatTable(const CampaignReport& rep) {
  std::string out;
  char line[400];
  std::snprintf(line, sizeof line, "%-34s %-4s %8s %8s %8s %6s %9s %9s %10s\n", "case", "pass", "received",
                "accepted", "rejected", "lost", "max_err\"", "unflag\"", "recovery_s");
  out += line;
  for (const CaseResult& c : rep.cases) {
    char rec[32];
    if (c.score.recovered) {
      std::snprintf(rec, sizeof rec, "%.1f", c.score.recovery_s);
    } else {
      std::snprintf(rec, sizeof rec, "never");
    }
    std::snprintf(line, sizeof line, "%-34s %-4s %8llu %8llu %8llu %6llu %9.4f %9.4f %10s\n", c.name.c_str(),
                  c.passed ? "yes" : "NO", static_cast<unsigned long long>(c.packets.injected),
                  static_cast<unsigned long long>(c.packets.accepted),
                  static_cast<unsigned long long>(c.packets.rejected_total),
                  static_cast<unsigned long long>(c.packets.lost_in_framing), c.score.max_error_arcsec,
                  c.score.max_unflagged_error_arcsec, rec);
    out += line;
    for (const std::string& f : c.failures) out += "    FAIL: " + f + "\n";
  }
  return out;
}

}  // namespace lfe::sim::faults

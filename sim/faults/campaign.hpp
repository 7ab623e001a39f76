// Fault campaign (docs/design/faults.md, FLT-xxx): one recorded scenario, each fault applied as a
// transformation of the packet stream, the TC stream or the store file, run through the replay of
// the on-board code (ground/replay: RecordedStream -> CycleRunner -> Compensator, TableService,
// TableStore over a FileNvStore), and scored against the nominal run of the same recording:
// packet accounting, outputs more than 1" off the nominal without a flag that says so, recovery
// time. Host code (standard library, exceptions).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compensator/compensator.hpp"

namespace lfe::sim::faults {

// ---- streams ----

// One whole packet of a stream file (recorded telemetry or a TC stream), with its APID and CUC
// time; arrival_s orders the packets of a stream when a fault moves them (stable sort).
struct Packet {
  std::vector<uint8_t> bytes;
  uint16_t apid = 0;
  double t_s = 0.0;
  double arrival_s = 0.0;
};

// Splits a stream of whole CCSDS packets; throws std::runtime_error naming `what` and the octet
// where no whole packet starts.
std::vector<Packet> splitPackets(const std::vector<uint8_t>& stream, const std::string& what);
std::vector<uint8_t> joinPackets(const std::vector<Packet>& packets);

// ---- scoring (FLT-003, FLT-004) ----

// Flags that say an output is not of nominal quality (everything but attitude_valid and the two
// "corrected" bits). A cycle without attitude_valid is "no output".
constexpr uint16_t kWarningFlags =
    out_flags::kExtrapolated | out_flags::kDegraded | out_flags::kSingleHead | out_flags::kNoTable |
    out_flags::kTableOutOfWindow | out_flags::kModeUncalibrated | out_flags::kPhaseUnavailable |
    out_flags::kPhasePropagated | out_flags::kExternalOutOfCoverage | out_flags::kIbaAlarm;

// Names of the set bits of a flag word ("degraded", ...), lowest bit first.
std::vector<std::string> flagNames(uint16_t mask);

struct ScoreOptions {
  double period_s = 0.1;
  double threshold_arcsec = 1.0;  // an output farther than this from the nominal must be flagged
  uint16_t excusing_flags = 0;    // the flags that count as "says so" for this case
  double fault_start_s = 0.0;     // [s GPS] the fault's window
  double fault_end_s = 0.0;
};

struct Score {
  uint64_t cycles = 0;              // outputs of the faulted run
  uint64_t reference_cycles = 0;    // nominal outputs
  uint64_t missing_cycles = 0;      // nominal epochs without an output of the faulted run (restart)
  uint64_t no_output_cycles = 0;    // faulted outputs without attitude_valid
  uint64_t flagged_cycles = 0;      // valid outputs carrying an excusing flag
  uint64_t over_threshold_cycles = 0;            // valid outputs farther than the threshold
  uint64_t over_threshold_unflagged_cycles = 0;  // ... of them without an excusing flag (FLT-003)
  uint64_t unreferenced_cycles = 0;  // valid, unflagged outputs at epochs where the nominal has none
  double max_error_arcsec = 0.0;            // over every valid output
  double max_unflagged_error_arcsec = 0.0;  // over every valid output without an excusing flag
  double worst_unflagged_t_s = 0.0;         // where that maximum is
  bool recovered = false;  // from some epoch at or after the fault's end to the last: every
                           // output present, valid as the nominal is, within the threshold and
                           // without a warning flag the nominal lacks
  double recovery_s = 0.0;       // that epoch minus the fault's end
  uint64_t recovery_cycles = 0;  // nominal cycles in between
};

// Outputs of the faulted run against the nominal outputs, epoch by epoch (epochs on the cycle grid).
Score scoreOutputs(const std::vector<CycleOutput>& nominal, const std::vector<CycleOutput>& faulted,
                   const ScoreOptions& options);

// ---- packet accounting (FLT-002) ----

struct Accounting {
  uint64_t injected = 0;         // packets the campaign wrote into the recording(s)
  uint64_t received = 0;         // packets the host stream framed and handed to the board's ports
  uint64_t accepted = 0;         // the board's counters
  uint64_t rejected_total = 0;
  std::map<std::string, uint64_t> rejected;  // by reason (hal::rejectName)
  uint64_t lost_in_framing = 0;  // injected - received: packets the host stream could not frame
  uint64_t bytes_read = 0, bytes_framed = 0, bytes_skipped = 0;
};

// Board: accepted + rejected == received; stream: bytes read == framed + skipped; link: every
// injected packet either received or, when the case allows it (packet_bytes > 0: a corrupted
// primary header), lost in framing with exactly its octets skipped. Empty string when it holds.
std::string checkAccounting(const Accounting& a, size_t framing_loss_packet_bytes);

// ---- cases ----

struct Expectation {
  std::string what;
  double expected = 0.0;
  double actual = 0.0;
  bool ok = false;
};

struct CaseResult {
  std::string name;
  std::string requirement;  // the IDs the case verifies (docs/design/faults.md)
  std::string description;
  bool passed = false;
  std::vector<std::string> failures;
  double fault_start_rel_s = 0.0, fault_end_rel_s = 0.0;  // after the recording's start
  std::vector<std::string> excusing_flags;
  double max_recovery_s = 0.0;
  Accounting packets;
  uint64_t tc_injected = 0, tc_received = 0, tc_acks = 0;
  std::map<std::string, uint64_t> acks_by_reason;
  std::map<std::string, uint64_t> events;
  std::vector<uint16_t> table_ids;  // the output table_id after each switch, in order
  uint64_t boots = 1;
  Score score;
  std::vector<Expectation> expectations;
  double wall_s = 0.0;
  int signal = 0;  // the case's process died by this signal (a crash)
};

// Pass: no crash or error, accounting, no unflagged output above the threshold, recovered within
// max_recovery_s, every expectation met. Fills failures and passed.
void judge(CaseResult& r, size_t framing_loss_packet_bytes);

nlohmann::json toJson(const CaseResult& r);
CaseResult caseFromJson(const nlohmann::json& j);

struct CampaignOptions {
  std::string out_dir = "build/faults";
  double duration_s = 5676.0;  // one orbit of the simple scenario (490 km)
  uint64_t seed = 1;
  std::vector<std::string> only;  // case names; empty: all
  bool keep = false;              // keep the per-case work files under out_dir/work
  bool no_excuse = false;         // self-check: no flag excuses an output (cases that degrade must fail)
  std::function<void(const std::string&)> log;
};

struct CampaignReport {
  nlohmann::json recording;  // the scenario and the nominal run's figures
  std::vector<CaseResult> cases;
  double wall_s = 0.0;
  bool allPassed() const;
};

std::vector<std::string> caseNames();
std::string caseDescription(const std::string& name);

// Throws std::runtime_error for an unknown case name, a nominal run that is not clean, or I/O
// errors outside a case (errors inside a case fail that case).
CampaignReport runCampaign(const CampaignOptions& options);
nlohmann::json reportJson(const CampaignReport& report, const CampaignOptions& options);
std::string formatTable(const CampaignReport& report);

}  // namespace lfe::sim::faults

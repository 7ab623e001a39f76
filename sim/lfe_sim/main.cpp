// lfe-sim: scenario writing, replay of recorded telemetry through the on-board code, comparison
// against truth. `lfe-sim --help`, `lfe-sim <command> --help`.
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "core/compare.hpp"
#include "core/mission.hpp"
#include "core/replay.hpp"
#include "core/simple_scenario.hpp"
#if LFE_WITH_GROUND
#include "ground/generate.hpp"
#include "ground/gracefo_import.hpp"
#endif

namespace {

int runSimple(const std::string& out_dir, double duration_s, double start_s, uint64_t seed,
              double noise_cross, double noise_roll, const std::string& mission_path,
              const std::vector<std::string>& outages) {
  lfe::sim::SimpleScenario s = lfe::sim::defaultSimpleScenario();
  for (const auto& o : outages) s.outages.push_back(lfe::sim::parseOutage(o));
  s.duration_s = duration_s;
  s.t_start_s = start_s;
  s.seed = seed;
  s.noise_cross_arcsec = noise_cross;
  s.noise_roll_arcsec = noise_roll;
  if (!mission_path.empty()) s.mission = lfe::sim::loadMission(mission_path);
  const auto sum = lfe::sim::writeSimpleScenario(s, out_dir);
  std::fprintf(stderr,
               "simple: wrote %s/telemetry.bin (%llu star-sensor + %llu GPS packets, %.0f s), "
               "truth.csv (%llu epochs), table-true.bin, model-true.json, mission.json\n",
               out_dir.c_str(), static_cast<unsigned long long>(sum.star_packets),
               static_cast<unsigned long long>(sum.gps_packets), duration_s,
               static_cast<unsigned long long>(sum.truth_rows));
  return 0;
}

#if LFE_WITH_GROUND
int runGenerate(const std::string& path, const std::string& out_dir, double days, int64_t seed, bool quiet) {
  lfe::sim::Scenario s = lfe::sim::loadScenario(path);
  if (days > 0.0) s.days = days;
  if (seed >= 0) s.seed = static_cast<uint64_t>(seed);
  std::fprintf(stderr, "generate: scenario '%s' (%s), %.3g days from %.0f s GPS, seed %llu -> %s\n", path.c_str(),
               s.name.c_str(), s.days, s.t_start_gps_s, static_cast<unsigned long long>(s.seed), out_dir.c_str());
  std::function<void(double)> progress;
  if (!quiet) {
    progress = [](double f) {
      std::fprintf(stderr, "\rgenerate: %3.0f%%", 100.0 * f);
      if (f >= 1.0) std::fputc('\n', stderr);
    };
  }
  const auto sum = lfe::sim::generateScenario(s, out_dir, progress);
  const char* heads = "ABC";
  const char* pairs[3] = {"AB", "AC", "BC"};
  const char* sets[8] = {"AB", "AC", "BC", "A", "B", "C", "ABC", "Ext"};
  const char* axes[3] = {"yaw", "roll", "pitch"};
  const char* modes[8] = {"none", "A", "B", "AB", "C", "AC", "BC", "ABC"};
  nlohmann::json j;
  j["scenario"] = s.name;
  j["days"] = sum.days;
  j["inclination_deg"] = sum.inclination_deg;
  j["beta_deg"] = {sum.beta_start_deg, sum.beta_end_deg};
  j["manoeuvres"] = sum.manoeuvres;
  if (sum.gcp_passes > 0) j["gcp"] = {{"passes", sum.gcp_passes}, {"points", sum.gcp_points}};
  j["gps_packets"] = sum.gps_packets;
  j["bytes"] = sum.bytes;
  j["truth_rows"] = sum.truth_rows;
  for (int h = 0; h < 3; ++h) {
    const std::string n(1, heads[h]);
    j["heads"][n] = {{"packets", sum.star_packets[h]}, {"valid", sum.star_valid[h]},
                     {"sun_blinded", sum.star_sun_blinded[h]}, {"earth_blinded", sum.star_earth_blinded[h]},
                     {"acquiring", sum.star_acquiring[h]}};
  }
  for (int m = 0; m < 8; ++m) {
    if (sum.truth_rows_by_visible[m]) {
      j["visible_fraction"][modes[m]] = static_cast<double>(sum.truth_rows_by_visible[m]) / static_cast<double>(sum.truth_rows);
    }
  }
  for (int p = 0; p < 3; ++p) j["iba_range_arcsec"][pairs[p]] = {sum.iba_min_arcsec[p], sum.iba_max_arcsec[p]};
  for (int k = 0; k < 8; ++k) {
    if (k == 6) continue;
    for (int a = 0; a < 3; ++a) j["datum_range_arcsec"][sets[k]][axes[a]] = {sum.set_min_arcsec[k][a], sum.set_max_arcsec[k][a]};
  }
  std::ofstream(out_dir + "/summary.json") << j.dump(2) << "\n";
  std::printf("generate: %d day(s), inclination %.3f deg, beta %.2f..%.2f deg, %zu side-swing manoeuvres, "
              "%.1f MB of telemetry\n", sum.days, sum.inclination_deg, sum.beta_start_deg, sum.beta_end_deg,
              sum.manoeuvres, static_cast<double>(sum.bytes) / 1e6);
  for (int h = 0; h < 3; ++h) {
    std::printf("  head %c: %llu packets, %llu valid, %llu sun-blinded, %llu earth-blinded, %llu acquiring\n", heads[h],
                static_cast<unsigned long long>(sum.star_packets[h]), static_cast<unsigned long long>(sum.star_valid[h]),
                static_cast<unsigned long long>(sum.star_sun_blinded[h]),
                static_cast<unsigned long long>(sum.star_earth_blinded[h]),
                static_cast<unsigned long long>(sum.star_acquiring[h]));
  }
  std::printf("  GPS: %llu packets\n", static_cast<unsigned long long>(sum.gps_packets));
  for (int p = 0; p < 3; ++p) {
    std::printf("  inter-boresight deviation %s: %+.1f .. %+.1f arcsec\n", pairs[p], sum.iba_min_arcsec[p], sum.iba_max_arcsec[p]);
  }
  for (int k = 0; k < 8; ++k) {
    if (k == 6 || sum.set_max_arcsec[k][0] < sum.set_min_arcsec[k][0]) continue;
    std::printf("  true datum %-3s %s: yaw %+.1f..%+.1f  roll %+.1f..%+.1f  pitch %+.1f..%+.1f arcsec\n", sets[k],
                k == 7 ? "(ref->cam)" : "(->ref)   ", sum.set_min_arcsec[k][0], sum.set_max_arcsec[k][0],
                sum.set_min_arcsec[k][1], sum.set_max_arcsec[k][1], sum.set_min_arcsec[k][2], sum.set_max_arcsec[k][2]);
  }
  std::printf("  written: %s/{telemetry/day-NN.bin, truth/day-NN.csv, manoeuvres.csv, mission.json, "
              "model-true.json, summary.json}%s\n", out_dir.c_str(),
              sum.gcp_passes > 0 ? (", gcp/<site>-pNNN.csv (" + std::to_string(sum.gcp_passes) + " passes)").c_str() : "");
  return 0;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lfe-sim: recorded telemetry with truth, and host replay through the on-board code"};
  app.require_subcommand(1);

  auto* simple = app.add_subcommand("simple", "write a small scenario with known truth "
                                              "(circular orbit, nadir, sinusoidal LFE)");
  std::string s_out;
  double s_duration = 600.0, s_start = 1400000000.0, s_noise_cross = 0.0, s_noise_roll = 0.0;
  uint64_t s_seed = 1;
  std::string s_mission;
  std::vector<std::string> s_outages;
  simple->add_option("--out", s_out, "output directory (created if missing)")->required();
  simple->add_option("--duration", s_duration, "seconds of telemetry")->check(CLI::PositiveNumber)->capture_default_str();
  simple->add_option("--start", s_start, "start time [s GPS]")->check(CLI::PositiveNumber)->capture_default_str();
  simple->add_option("--seed", s_seed, "noise seed")->capture_default_str();
  simple->add_option("--noise-cross", s_noise_cross, "head noise about x and y, 1 sigma [arcsec]")->check(CLI::NonNegativeNumber)->capture_default_str();
  simple->add_option("--noise-roll", s_noise_roll, "head noise about the boresight, 1 sigma [arcsec]")->check(CLI::NonNegativeNumber)->capture_default_str();
  simple->add_option("--outage", s_outages, "head outage HEAD:FROM:TO [s after start], repeatable");
  simple->add_option("--mission", s_mission, "mission configuration JSON (default: built in)")->check(CLI::ExistingFile);

  auto* replay = app.add_subcommand("replay", "run recorded telemetry through the on-board "
                                              "compensator; one CSV row per cycle");
  lfe::sim::ReplayOptions ro;
  std::string r_mission;
  bool r_quiet = false;
  replay->add_option("--telemetry", ro.telemetry_path, "recorded telemetry (packet stream)")->required()->check(CLI::ExistingFile);
  replay->add_option("--table", ro.table_path, "coefficient table image (default: no correction)")->check(CLI::ExistingFile);
  replay->add_option("--out", ro.out_csv, "output CSV")->required();
  replay->add_option("--tm", ro.tm_path, "also write the TM packets (attitude, diagnostics) here");
  replay->add_option("--mission", r_mission, "mission configuration JSON (default: built in)")->check(CLI::ExistingFile);
  replay->add_option("--commands", ro.commands_path, "TC stream (lfe-ground uplink) fed to the board at the "
                     "release time in each TC's CUC; acks and events go to --tm and the summary")
      ->check(CLI::ExistingFile);
  replay->add_option("--store", ro.store_path, "non-volatile store file of the board (created empty if missing; "
                     "restored at start, written at each activation)");
  replay->add_flag("--hex", ro.hex, "doubles as IEEE-754 bit patterns (golden files)");
  replay->add_flag("--quiet", r_quiet, "no progress on stderr");

  auto* compare = app.add_subcommand("compare", "camera attitude error of a replay against truth");
  std::string c_truth, c_replay;
  bool c_json = false;
  compare->add_option("--truth", c_truth, "truth.csv of the recording")->required()->check(CLI::ExistingFile);
  compare->add_option("--replay", c_replay, "replay CSV (decimal)")->required()->check(CLI::ExistingFile);
  compare->add_flag("--json", c_json, "print JSON instead of text");
  bool c_reference = false;
  compare->add_flag("--reference", c_reference, "compare with the true reference datum (q_cam D(Ext), lfe-sim "
                                                "generate's truth) instead of the camera: for internal-only tables");

#if LFE_WITH_GROUND
  auto* generate = app.add_subcommand("generate", "write days of realistic recorded telemetry with truth "
                                                  "from a scenario file (sim/scenarios/*.json)");
  std::string g_scenario, g_out;
  double g_days = 0.0;
  int64_t g_seed = -1;
  bool g_quiet = false;
  generate->add_option("--scenario", g_scenario, "scenario file (docs/icd/scenario-file.md)")->required()->check(CLI::ExistingFile);
  generate->add_option("--out", g_out, "output directory (created if missing)")->required();
  generate->add_option("--days", g_days, "override the scenario's duration [days]")->check(CLI::PositiveNumber);
  generate->add_option("--seed", g_seed, "override the scenario's seed")->check(CLI::NonNegativeNumber);
  generate->add_flag("--quiet", g_quiet, "no progress on stderr");

  auto* gf = app.add_subcommand("import-gracefo", "GRACE-FO Level-1 SCA1A/GNV1B/QSA1B -> telemetry.bin + "
                                                 "mission.json (docs/design/gracefo-import.md)");
  lfe::sim::gracefo::ImportOptions go;
  std::string g_sat = "C";
  gf->add_option("--data", go.data_dir, "directory of the RL04 ASCII products (one day)")->required()->check(CLI::ExistingDirectory);
  gf->add_option("--satellite", g_sat, "C (GRACE-FO 1) or D (GRACE-FO 2)")->required()->check(CLI::IsMember({"C", "D"}));
  gf->add_option("--out", go.out_dir, "output directory (created if missing)")->required();
  gf->add_option("--time-offset", go.time_offset_s, "extra offset added to SCA1A times [s] (sensitivity checks)")->capture_default_str();
  gf->add_option("--max-confid", go.max_confid, "sca_confid above this is sent invalid (255: no limit)")->check(CLI::Range(0, 255))->capture_default_str();
  gf->add_flag("!--no-clock-correction", go.clock_correction, "take SCA1A OBC time as GPS time (no TIM1B/CLK1B)");
#endif

  CLI11_PARSE(app, argc, argv);
  try {
#if LFE_WITH_GROUND
    if (generate->parsed()) return runGenerate(g_scenario, g_out, g_days, g_seed, g_quiet);
#endif
    if (simple->parsed()) {
      return runSimple(s_out, s_duration, s_start, s_seed, s_noise_cross, s_noise_roll, s_mission, s_outages);
    }
    if (replay->parsed()) {
      if (!r_mission.empty()) ro.mission = lfe::sim::loadMission(r_mission);
      if (!r_quiet) {
        ro.progress = [](double f) {
          std::fprintf(stderr, "\rreplay: %3.0f%%", 100.0 * f);
          if (f >= 1.0) std::fputc('\n', stderr);
        };
      }
      const auto sum = lfe::sim::runReplay(ro);
      if (!r_quiet) std::fputc('\n', stderr);
      std::cerr << lfe::sim::formatSummary(sum);
      return 0;
    }
#if LFE_WITH_GROUND
    if (gf->parsed()) {
      go.satellite = g_sat[0];
      std::cout << lfe::sim::gracefo::formatImportSummary(go, lfe::sim::gracefo::importGracefo(go));
      return 0;
    }
#endif
    if (compare->parsed()) {
      const auto r = lfe::sim::compareToTruth(c_truth, c_replay, c_reference);
      const char* modes[8] = {"none", "A", "B", "AB", "C", "AC", "BC", "ABC"};
      if (c_json) {
        nlohmann::json j = {{"matched", r.matched}, {"valid", r.valid}, {"rms_arcsec", r.rms_arcsec},
                            {"max_arcsec", r.max_arcsec}};
        for (int m = 0; m < 8; ++m) {
          if (r.rows_by_mode[m]) j["rms_by_mode_arcsec"][modes[m]] = r.rms_by_mode_arcsec[m];
        }
        std::cout << j.dump(2) << "\n";
      } else {
        std::printf("camera attitude error vs truth: %llu epochs (%llu valid), RMS %.6f arcsec, max %.6f arcsec\n",
                    static_cast<unsigned long long>(r.matched), static_cast<unsigned long long>(r.valid),
                    r.rms_arcsec, r.max_arcsec);
      }
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lfe-sim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

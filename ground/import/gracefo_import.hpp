// GRACE-FO Level-1 (RL04 ASCII) -> our recorded telemetry: SCA1A per-head star-camera
// quaternions and GNV1B Earth-fixed orbit become star-sensor and GPS packets (docs/icd/), QSA1B
// camera alignments become mission.json installations. Conventions and measured figures:
// docs/design/gracefo-import.md.
//
// Frames and names (verified on the 2023-06-01 products, docs/design/gracefo-import.md):
//   SCA1A q  = q_inertial_from_cam  (camera head frame, boresight +Z, into inertial), scalar first
//   SCA1B q  = q_inertial_from_sc   (GRACE-FO spacecraft/science reference frame SRF)
//   QSA1B q  = q_cam_from_sc; the installation is its conjugate q_sc_from_cam
//   body     = the GRACE-FO SRF (not our x-along-track / z-nadir body frame)
// Time: GRACE-FO seconds past 2000-01-01T12:00:00 GPS; SCA1A is in OBC time, taken to receiver
// time with TIM1B and to GPS time with CLK1B (GPS = rcv + eps_time).
#pragma once

#include <array>
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "common/types.hpp"

namespace lfe::sim::gracefo {

// 2000-01-01T12:00:00 GPS in our CUC time (seconds since 1980-01-06T00:00:00 GPS):
// 7300.5 days. GRACE-FO time + this = our time.
constexpr double kGpsSecondsAtGraceEpoch = 630763200.0;

// ---- records of the products (line = 1-based line number in the file, for messages) ----
struct Sca1aRecord {
  double t_obc_s;                  // [s OBC] since 2000-01-01T12:00 (integer + microseconds)
  char satellite;                  // 'C' or 'D'
  int sca_id;                      // 1..3 (our heads A..C)
  WireQuat q_inertial_from_cam;    // as in the file (not normalised)
  int nlocks, nstars, confid;
  uint8_t sca_mode;                // bit 0 = rightmost character of the file's bit string
  uint8_t qualflg;
  int line;
};

struct Sca1bRecord {
  double t_gps_s;                  // [s GPS] GRACE-FO time (since 2000-01-01T12:00 GPS)
  int sca_id;                      // bit mask of heads used (+16 IMU)
  WireQuat q_inertial_from_sc;
  double qual_rss;
  uint8_t qualflg;
  int line;
};

struct Gnv1bRecord {
  double t_gps_s;                  // [s GPS] GRACE-FO time
  char coord_ref;                  // 'E' Earth-fixed
  double r_m[3];                   // [m]
  double v_m_s[3];                 // [m/s] time derivative of r in the same frame
  uint8_t qualflg;
  int line;
};

struct Qsa1bRecord {
  int sca_id;
  WireQuat q_cam_from_sc;          // as in the file
  int line;
};

struct Tim1bRecord {  // OBC time -> receiver time
  double t_obc_s;
  double t_rcv_s;
  int line;
};

struct Clk1bRecord {  // receiver time -> GPS time: GPS = rcv + eps
  double t_rcv_s;
  double eps_s;
  double drift_s_s;
  uint8_t qualflg;
  int line;
};

// Parsers: `name` is used in error messages ("name:line: ..."). Each checks that the header
// declares the 2000-01-01T12:00:00 epoch, reads up to its end marker ("# End of YAML header" or
// "END OF HEADER") and then one record per non-empty line. Throw std::runtime_error naming the
// file and the line on a malformed record (column count, number, flag string, value range).
std::vector<Sca1aRecord> parseSca1a(std::istream& in, const std::string& name);
std::vector<Sca1bRecord> parseSca1b(std::istream& in, const std::string& name);
std::vector<Gnv1bRecord> parseGnv1b(std::istream& in, const std::string& name);
std::vector<Qsa1bRecord> parseQsa1b(std::istream& in, const std::string& name);
std::vector<Tim1bRecord> parseTim1b(std::istream& in, const std::string& name);
std::vector<Clk1bRecord> parseClk1b(std::istream& in, const std::string& name);

// "11000001" -> 0xC1 (bit 0 is the rightmost character). False for other text.
bool parseFlagBits(const std::string& text, uint8_t& out);

// OBC time -> GPS time (both GRACE-FO seconds): receiver offset (rcv - obc) interpolated linearly
// in TIM1B (held constant outside it), then eps interpolated linearly in CLK1B (outside it,
// extrapolated with the nearest record's drift). Empty tables contribute 0.
class ClockModel {
 public:
  ClockModel(std::vector<Tim1bRecord> tim, std::vector<Clk1bRecord> clk);
  double rcvFromObc(double t_obc_s) const;
  double epsAtRcv(double t_rcv_s) const;
  double gpsFromObc(double t_obc_s) const { const double r = rcvFromObc(t_obc_s); return r + epsAtRcv(r); }

 private:
  std::vector<Tim1bRecord> tim_;
  std::vector<Clk1bRecord> clk_;
};

// Status of one SCA1A record in our packet (docs/design/gracefo-import.md "Status mapping").
enum class SampleFate : uint8_t {
  Valid = 0,          // kAttitudeValid | kTracking
  ModeInvalid = 1,    // sca_mode bit 0 (data validity) clear
  NonStellar = 2,     // sca_mode or qualflg bit 3 (non-stellar object) set
  BadQuaternion = 3,  // not finite, or | |q| - 1 | > kMaxNormError: identity sent
  LowConfidence = 4,  // sca_confid above the option's limit
  kCount = 5
};
constexpr int kFateCount = static_cast<int>(SampleFate::kCount);
const char* fateName(SampleFate f);

constexpr double kMaxNormError = 1e-3;  // a quaternion further from unit is corrupt, not rounded

// The star-sensor sample of one record (time already converted), and why it has that status.
// Valid records carry the normalised quaternion with w >= 0.
StarSample toStarSample(const Sca1aRecord& r, double t_s, int max_confid, SampleFate& fate);

struct ImportOptions {
  std::string data_dir;          // directory holding the *_YYYY-MM-DD_<sat>_04.txt products
  char satellite = 'C';
  std::string out_dir;
  bool clock_correction = true;  // TIM1B + CLK1B; false: OBC time taken as GPS time
  double time_offset_s = 0.0;    // extra offset added to every SCA1A time (for sensitivity checks)
  int max_confid = 255;          // sca_confid above this: LowConfidence (255: no limit)
};

struct HeadReport {
  uint64_t packets = 0;
  uint64_t by_fate[kFateCount] = {};
  double max_norm_error = 0.0;   // max | |q| - 1 | of the file's quaternions (valid records)
  // Agreement with SCA1B (interpolated to the sample time): error rotation of the predicted
  // q_inertial_from_sc against SCA1B, expressed in the camera frame [arcsec].
  uint64_t sca1b_n = 0;
  double mean_arcsec[3] = {};    // x, y cross-boresight, z about boresight
  double sd_arcsec[3] = {};
  double rms_cross_arcsec = 0.0; // sqrt(mean(ex^2 + ey^2))
  double max_total_arcsec = 0.0; // largest total rotation angle
  double mean_sc_arcsec[3] = {}; // the same mean error in spacecraft (SRF) axes: a time offset
                                 // dt adds omega_sc dt to every head alike, an alignment error
                                 // of one head only to its own
};

struct PairReport {
  double nominal_deg = 0.0;      // inter-boresight angle from QSA1B
  uint64_t n = 0;                // epochs with both heads valid (decoded back from telemetry.bin)
  double mean_arcsec = 0.0, sd_arcsec = 0.0, min_arcsec = 0.0, max_arcsec = 0.0;
  double slope_arcsec_per_s = 0.0;  // least-squares drift of the deviation over the span
};

struct ImportSummary {
  std::array<std::string, 6> files;  // SCA1A, SCA1B, GNV1B, QSA1B, TIM1B, CLK1B paths used
  HeadReport heads[kHeadCount];
  uint64_t gps_packets = 0;
  double t_first_s = 0.0, t_last_s = 0.0;  // [s GPS, ours] first and last packet
  double clock_rcv_minus_obc_s[2] = {};    // range of the TIM1B offset over the SCA1A span
  double clock_eps_s[2] = {};              // range of the CLK1B eps over the SCA1A span
  WireQuat q_sc_from_cam[kHeadCount];      // the installations written to mission.json
  PairReport pairs[kPairCount];            // AB, AC, BC
};

// Reads the products, writes OUT/telemetry.bin and OUT/mission.json, then decodes telemetry.bin
// back with the codec for the inter-boresight angles. Throws std::runtime_error naming the file.
ImportSummary importGracefo(const ImportOptions& options);

std::string formatImportSummary(const ImportOptions& options, const ImportSummary& s);

}  // namespace lfe::sim::gracefo

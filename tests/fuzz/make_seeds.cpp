// lfe-fuzz-seeds OUT_DIR: writes the fuzz targets' seed corpora, OUT_DIR/<target>/<name>.bin,
// deterministically (fixed values, no clock, no random state) with our own encoders, so every
// seed is a packet, table or stream the code under test must handle, and most of them are ones
// it must accept. The committed corpora in tests/fuzz/<target>/ are this program's output: the
// check fuzz.seeds (make test) regenerates them and fails on any difference; `make fuzz-seeds`
// rewrites them. Adding a target: one more function below and its name in main.
#include <sys/stat.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "codec/crc16.hpp"
#include "codec/cuc.hpp"
#include "codec/packets.hpp"
#include "codec/space_packet.hpp"
#include "codec/telecommands.hpp"
#include "table/table.hpp"

namespace {

using Bytes = std::vector<uint8_t>;
using namespace lfe;
using namespace lfe::hal;

std::string g_out;

void ensureDir(const std::string& path) {
  if (mkdir(path.c_str(), 0755) != 0) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
      std::fprintf(stderr, "lfe-fuzz-seeds: cannot create %s\n", path.c_str());
      std::exit(1);
    }
  }
}

void write(const std::string& target, const std::string& name, const Bytes& b) {
  ensureDir(g_out + "/" + target);
  const std::string path = g_out + "/" + target + "/" + name + ".bin";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || std::fwrite(b.data(), 1, b.size(), f) != b.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "lfe-fuzz-seeds: cannot write %s\n", path.c_str());
    std::exit(1);
  }
}

void reseal(Bytes& b) { putU16(b.data() + b.size() - 2u, crc16Ccitt(b.data(), b.size() - 2u)); }

void append(Bytes& to, const Bytes& b) { to.insert(to.end(), b.begin(), b.end()); }

// ---- packets (values as in the ICD examples) ----
StarSample star(Head head, double t_s, uint16_t seq) {
  return StarSample{head, seq, t_s, {0.5, 0.5, -0.5, 0.5}, star_status::kAttitudeValid | star_status::kTracking, 12};
}

GpsFix gps(double t_s, uint16_t seq) {
  return GpsFix{seq, t_s, {-2213829.887, 5215456.376, 3869830.997}, {-188.197, 4552.314, -6204.102},
                gps_status::kFixValid, 9};
}

Bytes encode(const StarSample& s) {
  Bytes b(kStarSampleBytes);
  if (encodeStarSample(s, b.data(), b.size()) != b.size()) std::exit(2);
  return b;
}
Bytes encode(const GpsFix& g) {
  Bytes b(kGpsFixBytes);
  if (encodeGpsFix(g, b.data(), b.size()) != b.size()) std::exit(2);
  return b;
}
Bytes encode(const AttitudeTm& a) {
  Bytes b(kAttitudeTmBytes);
  if (encodeAttitudeTm(a, b.data(), b.size()) != b.size()) std::exit(2);
  return b;
}
Bytes encode(const DiagnosticsTm& d) {
  Bytes b(kDiagnosticsTmBytes);
  if (encodeDiagnosticsTm(d, b.data(), b.size()) != b.size()) std::exit(2);
  return b;
}

AttitudeTm attitude() {
  return AttitudeTm{9876, 1400000000.5, {0.5, -0.5, 0.5, 0.5}, 7,
                    static_cast<uint16_t>(out_flags::kAttitudeValid | out_flags::kInternalCorrected |
                                          out_flags::kExternalCorrected),
                    3, 1.25};
}

DiagnosticsTm diagnostics() {
  DiagnosticsTm d{};
  d.seq_count = 77;
  d.t_s = 1400000000.5;
  d.mode = 7;
  d.iba_valid_mask = 7;
  for (int i = 0; i < 3; ++i) {
    d.iba_deviation_rad[i] = 1e-5 * (i + 1);
    d.internal_correction_rad[i] = -2e-5 * (i + 1);
    d.external_correction_rad[i] = 3e-5 * (i + 1);
  }
  for (int i = 0; i < kDiagAcceptedSlots; ++i) d.accepted[i] = 1000u + static_cast<uint32_t>(i);
  d.rejected[static_cast<int>(Reject::BadCrc)] = 3;
  d.rejected[static_cast<int>(Reject::Stale)] = 1;
  return d;
}

void starSeeds() {
  write("star_sample", "head_a", encode(star(Head::A, 1400000000.25, 1)));
  write("star_sample", "head_b", encode(star(Head::B, 1400000000.5, 16383)));
  write("star_sample", "head_c", encode(star(Head::C, 1400000000.75, 2)));
  StarSample blind = star(Head::A, 1400000001.0, 3);
  blind.status = star_status::kSunInFov;  // decoded as is: the board counts SensorInvalid
  write("star_sample", "sun_blinded", encode(blind));
  Bytes early = encode(star(Head::B, 300000000.125, 4));  // coarse < 2^29: exact CUC round trip
  write("star_sample", "early_time", early);
  Bytes bad_crc = encode(star(Head::C, 1400000001.5, 5));
  bad_crc.back() ^= 0x01u;
  write("star_sample", "bad_crc", bad_crc);
}

void gpsSeeds() {
  write("gps_fix", "fix", encode(gps(1400000001.0, 321)));
  GpsFix no_fix = gps(1400000002.0, 322);
  no_fix.status = 0;
  write("gps_fix", "no_fix", encode(no_fix));
  GpsFix far = gps(1400000003.0, 323);
  far.r_ecef_m[0] = 9.0e6;  // out of range: rejected
  write("gps_fix", "out_of_range", encode(far));
}

void attitudeSeeds() {
  write("attitude_tm", "corrected", encode(attitude()));
  AttitudeTm none{1, 1400000000.0, {1.0, 0.0, 0.0, 0.0}, 0,
                  static_cast<uint16_t>(out_flags::kNoTable | out_flags::kPhaseUnavailable), 0, 0.0};
  write("attitude_tm", "no_heads", encode(none));
}

void diagnosticsSeeds() {
  write("diagnostics_tm", "counters", encode(diagnostics()));
  DiagnosticsTm zero{};
  zero.t_s = 1400000000.0;
  write("diagnostics_tm", "zero", encode(zero));
}

void spacePacketSeeds() {
  write("space_packet", "star", encode(star(Head::A, 1400000000.25, 1)));
  write("space_packet", "gps", encode(gps(1400000001.0, 321)));
  write("space_packet", "attitude_tm", encode(attitude()));
  write("space_packet", "header_only", Bytes{0x09, 0x01, 0xC0, 0x01, 0x00, 0x2C});
  write("space_packet", "telecommand", Bytes{0x18, 0x80, 0xC0, 0x00, 0x00, 0x08, 0, 0, 0, 1, 0, 0, 0});
  write("space_packet", "idle_no_secondary", Bytes{0x07, 0xFF, 0xC0, 0x00, 0x00, 0x00, 0x00});
}

Bytes cucBytes(double t_s) {
  Bytes b(kCucBytes);
  if (!putCuc(b.data(), t_s)) std::exit(2);
  return b;
}

Bytes f64Bytes(uint64_t bits) {
  Bytes b(8);
  putU64(b.data(), bits);
  return b;
}

void cucSeeds() {
  write("cuc", "mission_time", cucBytes(1400000000.25));
  write("cuc", "before_2p29", cucBytes(536870911.999999940395));  // last fine tick before 2^29 s
  write("cuc", "all_ones", Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF});
  write("cuc", "odd_fine_after_2p30", Bytes{0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01});
  double t = 1400000000.25;
  uint64_t bits = 0;
  std::memcpy(&bits, &t, sizeof bits);
  write("cuc", "f64_mission_time", f64Bytes(bits));
  write("cuc", "f64_minus_zero", f64Bytes(0x8000000000000000ull));
  write("cuc", "f64_nan", f64Bytes(0x7FF8000000000000ull));
  write("cuc", "f64_2p32", f64Bytes(0x41F0000000000000ull));
  write("cuc", "f64_below_2p32", f64Bytes(0x41EFFFFFFFFFFFFFull));
  write("cuc", "f64_tiny", f64Bytes(0x0000000000000001ull));
}

CoefficientTable table(int harmonics, uint8_t mask, Pair reference, PhaseSource phase) {
  CoefficientTable t{};
  t.table_id = 0x1234;
  t.created_gps_s = 1400000000u;
  t.valid_from_gps_s = 1400086400u;
  t.valid_until_gps_s = 1402678400u;
  t.reference = reference;
  t.phase_source = phase;
  t.harmonics = static_cast<uint8_t>(harmonics);
  t.set_mask = mask;
  if (phase == PhaseSource::Time) {
    t.t0_gps_s = 1400000000.0;
    t.omega0_rad_s = 0.0011;  // [rad/s] about one orbit in 95 min
  }
  t.ext_cover_start_rad = 1.0471975511965976;
  t.ext_cover_length_rad = 3.141592653589793;
  for (int s = 0; s < kSetCount; ++s) {
    if (((mask >> s) & 1) == 0) continue;
    for (int ax = 0; ax < kAxisCount; ++ax) {
      AxisCoefficients& c = t.sets[s].axis[ax];
      c.a0_arcsec = toCoefficient(10.0 * (s + 1) - 7.5 * ax);
      for (int n = 0; n < harmonics; ++n) {
        c.a_arcsec[n] = toCoefficient((5.0 + s - ax) / (n + 1));
        c.b_arcsec[n] = toCoefficient(-(3.0 + ax) / (n + 2));
      }
    }
  }
  return t;
}

Bytes encode(const CoefficientTable& t) {
  Bytes b(kMaxTableImageSize);
  const size_t n = encodeTable(t, b.data(), b.size());
  if (n == 0) std::exit(2);
  b.resize(n);
  return b;
}

void tableSeeds() {
  const uint8_t all_but_bc = static_cast<uint8_t>(0xFFu & ~setBit(SetId::BC));
  write("table", "argument_of_latitude_m8_all_sets", encode(table(8, all_but_bc, Pair::BC, PhaseSource::ArgumentOfLatitude)));
  write("table", "time_m2_internal_ext",
        encode(table(2, setBit(SetId::AB) | setBit(SetId::AC) | setBit(SetId::Ext), Pair::BC, PhaseSource::Time)));
  write("table", "m0_no_sets", encode(table(0, 0, Pair::AB, PhaseSource::ArgumentOfLatitude)));
  CoefficientTable full_cover = table(1, setBit(SetId::Ext), Pair::AC, PhaseSource::ArgumentOfLatitude);
  full_cover.ext_cover_start_rad = 0.0;
  full_cover.ext_cover_length_rad = 6.283185307179586;
  write("table", "m1_ext_full_cover", encode(full_cover));
}

// ---- table-service telecommand streams (docs/icd/telecommands.md) ----
TableCommand tcOf(TcCode code, uint16_t table_id, double t_s, uint16_t seq) {
  TableCommand c{};
  c.code = code;
  c.table_id = table_id;
  c.t_s = t_s;
  c.seq_count = seq;
  c.dump_segment_bytes = 64;
  return c;
}

void appendTc(Bytes& to, const TableCommand& c) {
  Bytes b(kMaxTcBytes);
  const size_t n = encodeTableCommand(c, b.data(), b.size());
  if (n == 0) std::exit(2);
  b.resize(n);
  append(to, b);
}

// One LOAD of image octets [off, off + len), released at 0.1 s per sequence count.
void appendLoadSegment(Bytes& to, const Bytes& image, uint16_t table_id, size_t off, size_t len, uint16_t& seq) {
  TableCommand c = tcOf(TcCode::Load, table_id, 1400000000.0 + 0.1 * seq, seq);
  c.image_length = static_cast<uint16_t>(image.size());
  c.offset = static_cast<uint16_t>(off);
  c.length = static_cast<uint16_t>(len);
  c.data = image.data() + off;
  appendTc(to, c);
  ++seq;
}

// LOAD of image in segments of seg octets, from the last segment down when reversed.
void appendLoad(Bytes& to, const Bytes& image, uint16_t table_id, size_t seg, bool reversed, uint16_t& seq) {
  const size_t count = (image.size() + seg - 1) / seg;
  for (size_t k = 0; k < count; ++k) {
    const size_t off = (reversed ? count - 1 - k : k) * seg;
    appendLoadSegment(to, image, table_id, off, image.size() - off < seg ? image.size() - off : seg, seq);
  }
}

void telecommandSeeds() {
  CoefficientTable t = table(1, setBit(SetId::AB) | setBit(SetId::Ext), Pair::BC, PhaseSource::ArgumentOfLatitude);
  t.table_id = 42;
  t.valid_from_gps_s = 1399990000u;
  const Bytes image = encode(t);  // 140 octets
  uint16_t seq = 0;
  auto next = [&](TcCode code, uint16_t id) { const TableCommand c = tcOf(code, id, 1400000000.0 + 0.1 * seq, seq); ++seq; return c; };
  // The lifecycle: load, validate, activate at the next cycle, dump the active table, status.
  Bytes life;
  appendLoad(life, image, 42, 64, false, seq);
  appendTc(life, next(TcCode::Validate, 42));
  appendTc(life, next(TcCode::Activate, 42));
  appendTc(life, next(TcCode::Dump, 0));
  appendTc(life, next(TcCode::Status, 0));
  write("telecommand", "lifecycle", life);
  // Reversed segments, activation at a commanded time, then a second table aborted half-loaded.
  seq = 0;
  Bytes timed;
  appendLoad(timed, image, 42, 50, true, seq);
  appendTc(timed, next(TcCode::Validate, 42));
  TableCommand at = next(TcCode::Activate, 42);
  at.activation = ActivationMode::AtTime;
  at.activate_at_gps_s = 1400000001.5;
  appendTc(timed, at);
  t.table_id = 43;
  const Bytes second = encode(t);
  appendLoadSegment(timed, second, 43, 0, 100, seq);  // 100 of 140 octets
  appendTc(timed, next(TcCode::Abort, 43));
  TableCommand dump_inactive = next(TcCode::Dump, 0);
  dump_inactive.dump_which = DumpWhich::Inactive;
  appendTc(timed, dump_inactive);
  write("telecommand", "timed_activation_abort", timed);
  // Refusals: a conflicting segment, an incomplete validate, a corrupt image validated, bad arguments.
  seq = 0;
  Bytes bad;
  Bytes corrupt = image;
  corrupt[100] ^= 0x01u;  // a coefficient bit: the table CRC fails at VALIDATE
  appendLoad(bad, corrupt, 42, 64, false, seq);
  Bytes conflict = image;
  conflict[10] ^= 0x80u;
  appendLoadSegment(bad, conflict, 42, 0, 20, seq);
  appendTc(bad, next(TcCode::Validate, 42));
  appendTc(bad, next(TcCode::Activate, 42));
  TableCommand mode = next(TcCode::Activate, 42);
  mode.activation = static_cast<ActivationMode>(2);
  appendTc(bad, mode);
  TableCommand small = next(TcCode::Dump, 0);
  small.dump_segment_bytes = 8;
  appendTc(bad, small);
  write("telecommand", "refusals", bad);
  // One STATUS alone: the shortest TC (17 octets).
  seq = 0;
  Bytes status;
  appendTc(status, next(TcCode::Status, 0));
  write("telecommand", "status", status);
}

// A few seconds of three heads at 10 Hz and GPS at 1 Hz, in arrival order.
Bytes stream(double t0, int tenths) {
  Bytes s;
  uint16_t seq = 0;
  for (int k = 0; k < tenths; ++k) {
    const double t = t0 + 0.1 * k;
    for (int h = 0; h < kHeadCount; ++h) append(s, encode(star(static_cast<Head>(h), t, seq)));
    if (k % 10 == 0) append(s, encode(gps(t, seq)));
    ++seq;
  }
  return s;
}

void streamSeeds() {
  write("recorded_stream", "clean", stream(1400000000.0, 12));
  Bytes noisy;
  append(noisy, Bytes{0xDE, 0xAD, 0xBE, 0xEF});  // resynchronisation
  append(noisy, stream(1400000000.0, 3));
  Bytes idle{0x07, 0xFF, 0xC0, 0x00, 0x00, 0x03, 0x55, 0x55, 0x00, 0x00};  // foreign APID, CRC good
  reseal(idle);
  append(noisy, idle);
  Bytes corrupt = encode(star(Head::B, 1400000000.35, 9));
  corrupt[20] ^= 0x40u;  // CRC no longer checks: untimed, delivered in order
  append(noisy, corrupt);
  append(noisy, stream(1400000000.4, 3));
  write("recorded_stream", "noisy", noisy);
  Bytes gap = stream(1400000000.0, 3);
  append(gap, stream(1400000100.0, 3));  // a 100 s gap in the recording
  append(gap, encode(star(Head::A, 1500000000.0, 7)));  // a single wrong tag
  append(gap, stream(1400000100.3, 2));
  write("recorded_stream", "gap_and_wrong_tag", gap);
  Bytes tail = stream(1400000000.0, 2);
  const Bytes last = encode(gps(1400000000.2, 9));
  tail.insert(tail.end(), last.begin(), last.begin() + 30);  // cut by the end of the file
  write("recorded_stream", "truncated_tail", tail);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lfe-fuzz-seeds OUT_DIR\n");
    return 1;
  }
  g_out = argv[1];
  ensureDir(g_out);
  starSeeds();
  gpsSeeds();
  attitudeSeeds();
  diagnosticsSeeds();
  spacePacketSeeds();
  cucSeeds();
  tableSeeds();
  streamSeeds();
  telecommandSeeds();
  return 0;
}

// The example dumps of docs/icd/*.md are real packets: every ```hex block whose name starts with a
// hal/codec prefix (star-sensor, gps, tm-attitude, tm-diagnostics) must decode to Reject::None,
// to exactly the values the page lists (hard-coded below), and the encoder must reproduce it
// octet for octet from those values. Other prefixes (e.g. coefficient-table) belong to other
// tests and are skipped. Each packet page (star-sensor-packet.md, gps-packet.md, tm-packets.md)
// must carry at least one dump of each of its packets; pages that are not binary interfaces
// (e.g. mission-config.md, JSON) have none.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "codec/telecommands.hpp"  // before CppUTest: it pulls in Eigen (placement new)

// CppUTest after the standard headers: its leak detector redefines new.
#include <CppUTest/TestHarness.h>

#include "codec/packets.hpp"
#include "codec_test_util.hpp"

using namespace lfe;
using namespace lfe::hal;
using namespace codec_test;

namespace {

// ---- the values listed next to each dump in the ICD pages ----

struct StarExpect {
  const char* name;
  StarSample value;
};
struct GpsExpect {
  const char* name;
  GpsFix value;
};
struct AttitudeExpect {
  const char* name;
  AttitudeTm value;
};
struct DiagnosticsExpect {
  const char* name;
  DiagnosticsTm value;
};

const StarExpect kStarExpect[] = {
    {"star-sensor-example-1",
     {Head::A, 4242, 1400000000.25, {0.5, 0.183012702, -0.683012702, 0.5}, 0x0011, 12}},
    {"star-sensor-example-2",
     {Head::B, 4102, 1400000000.35, {1.0, 0.0, 0.0, 0.0}, 0x0002, 0}},
};
const GpsExpect kGpsExpect[] = {
    {"gps-example-1",
     {321, 1400000001.0, {-2213829.887, 5215456.376, 3869830.997},
      {-188.197, 4552.314, -6204.102}, 0x01, 9}},
};
const AttitudeExpect kAttitudeExpect[] = {
    {"tm-attitude-example-1",
     {9876, 1400000000.5, {0.653281482, -0.27059805, 0.653281482, 0.27059805}, 7, 0x0007, 3,
      1.2345678}},
    {"tm-attitude-example-2", {9877, 1400000000.75, {1.0, 0.0, 0.0, 0.0}, 0, 0x0240, 0, 0.0}},
};
const DiagnosticsExpect kDiagnosticsExpect[] = {
    {"tm-diagnostics-example-1",
     {9876, 1400000000.5, 7, 7,
      {6.060171014e-05, -1.512618685e-04, 2.133180197e-04},
      {-1.502922411e-05, 3.975472185e-05, 2.133180197e-05},
      {3.636102608e-05, -5.817764173e-05, 1.226578613e-04},
      {1234567, 1234501, 1230012, 123456},
      {0, 0, 0, 0, 0, 3, 0, 0, 0, 4466, 2, 1, 0, 0, 0, 0}}},
};

// telecommands.md: the table service's TC and TM.
const uint8_t kSegment[32] = {0x4C, 0x46, 0x45, 0x54, 0x00, 0x02, 0x00, 0x2A, 0x00, 0x00, 0x00,
                              0x8C, 0x53, 0x72, 0x4E, 0x00, 0x53, 0x73, 0x9F, 0x80, 0x53, 0x9B,
                              0x2C, 0x80, 0x02, 0x01, 0x01, 0x81, 0x00, 0x00, 0x00, 0x00};
struct TcExpect {
  const char* name;
  TableCommand value;
};
TableCommand tc(TcCode code, uint16_t seq, double t, uint16_t id) {
  TableCommand c{};
  c.code = code;
  c.seq_count = seq;
  c.t_s = t;
  c.table_id = id;
  return c;
}
TableCommand tcLoad() {
  TableCommand c = tc(TcCode::Load, 17, 1400002000.0, 42);
  c.image_length = 140;
  c.length = 32;
  c.data = kSegment;
  return c;
}
TableCommand tcActivate() {
  TableCommand c = tc(TcCode::Activate, 25, 1400002002.0, 42);
  c.activation = ActivationMode::AtTime;
  c.activate_at_gps_s = 1400003600.0;
  return c;
}
TableCommand tcDump() {
  TableCommand c = tc(TcCode::Dump, 27, 1400002004.0, 0);
  c.dump_which = DumpWhich::Active;
  c.dump_segment_bytes = 512;
  return c;
}
const TcExpect kTcExpect[] = {
    {"tc-load-example-1", tcLoad()},
    {"tc-validate-example-1", tc(TcCode::Validate, 24, 1400002001.0, 42)},
    {"tc-activate-example-1", tcActivate()},
    {"tc-abort-example-1", tc(TcCode::Abort, 26, 1400002003.0, 42)},
    {"tc-dump-example-1", tcDump()},
    {"tc-status-example-1", tc(TcCode::Status, 28, 1400002005.0, 0)},
};
struct AckExpect {
  const char* name;
  AckTm value;
};
const AckExpect kAckExpect[] = {{"tm-ack-example-1", {301, 1400002000.1, 17, 1, 0, 0}},
                                {"tm-ack-example-2", {302, 1400002001.1, 24, 2, 8, 5}}};
struct EventExpect {
  const char* name;
  EventTm value;
};
const EventExpect kEventExpect[] = {
    {"tm-event-example-1", {55, 1400003600.0, {TableEventId::Activated, 0, 42, 0}}},
    {"tm-event-example-2", {56, 1400000000.0, {TableEventId::StoreRestored, 1, 41, 7}}}};
struct StatusExpect {
  const char* name;
  StatusTm value;
};
StatusTm statusExample() {
  StatusTm s{};
  s.seq_count = 9;
  s.t_s = 1400002005.1;
  s.status.active_table_id = 41;
  s.status.has_active = true;
  s.status.buffer_state = BufferState::Validated;
  s.status.inactive_table_id = 42;
  s.status.inactive_image_length = 140;
  s.status.inactive_bytes_loaded = 140;
  s.status.activation_pending = true;
  s.status.pending_mode = ActivationMode::AtTime;
  s.status.pending_at_gps_s = 1400003600.0;
  s.status.store_sequence = 7;
  s.status.tc_accepted = 12;
  s.status.tc_rejected = 1;
  return s;
}
const StatusExpect kStatusExpect[] = {{"tm-status-example-1", statusExample()}};
struct DumpTmExpect {
  const char* name;
  DumpTm value;
};
const DumpTmExpect kDumpTmExpect[] = {
    {"tm-table-dump-example-1", {3, 1400002004.1, 0, 42, 140, 0, 32, kSegment}}};

// ---- extraction ----

struct Dump {
  std::string page;
  std::string name;
  std::vector<uint8_t> bytes;
  std::string format_error;  // empty when the block follows the README's dump format
};

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;  // upper case is not the documented format
}

// Blocks whose opening fence starts the line: "```hex <name>".
std::vector<Dump> extractDumps(const std::string& page, const std::string& text) {
  std::vector<Dump> dumps;
  std::istringstream in(text);
  std::string line;
  Dump* open = nullptr;
  std::vector<size_t> line_lengths;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (open == nullptr) {
      if (line.rfind("```hex ", 0) == 0) {
        dumps.push_back(Dump{page, line.substr(7), {}, {}});
        open = &dumps.back();
        line_lengths.clear();
      }
      continue;
    }
    if (line.rfind("```", 0) == 0) {
      for (size_t i = 0; i + 1 < line_lengths.size(); ++i) {
        if (line_lengths[i] != 16) open->format_error = "a line other than the last has not 16 octets";
      }
      if (line_lengths.empty() || line_lengths.back() == 0 || line_lengths.back() > 16) {
        open->format_error = "empty block or last line longer than 16 octets";
      }
      open = nullptr;
      continue;
    }
    std::istringstream tokens(line);
    std::string token;
    size_t count = 0;
    while (tokens >> token) {
      const int hi = token.size() == 2 ? hexValue(token[0]) : -1;
      const int lo = token.size() == 2 ? hexValue(token[1]) : -1;
      if (hi < 0 || lo < 0) {
        open->format_error = "token '" + token + "' is not two lower-case hex digits";
        continue;
      }
      open->bytes.push_back(static_cast<uint8_t>(hi * 16 + lo));
      ++count;
    }
    if (line.find("  ") != std::string::npos || (!line.empty() && line[0] == ' ')) {
      open->format_error = "octets must be separated by single spaces";
    }
    line_lengths.push_back(count);
  }
  if (open != nullptr) open->format_error = "block not closed";
  return dumps;
}

struct Page {
  std::string file;  // file name only
  std::string text;
};

// Every docs/icd/*.md: the build lists them (LFE_ICD_PAGES, "a.md,b.md,..." from a configure-time
// glob that re-runs when the folder changes), so the test needs no directory listing, which a
// bare-metal target with semihosting does not have.
std::vector<Page> readIcdPages() {
  std::vector<Page> pages;
  std::stringstream names(LFE_ICD_PAGES);
  std::string name;
  while (std::getline(names, name, ',')) {
    if (name.empty()) continue;
    std::ifstream f(std::string(LFE_SOURCE_DIR) + "/docs/icd/" + name, std::ios::binary);
    CHECK_TEXT(f.good(), ("cannot open docs/icd/" + name).c_str());
    std::ostringstream ss;
    ss << f.rdbuf();
    pages.push_back(Page{name, ss.str()});
  }
  std::sort(pages.begin(), pages.end(), [](const Page& a, const Page& b) { return a.file < b.file; });
  return pages;
}

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

std::string hexOf(const uint8_t* b, size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (size_t i = 0; i < n; ++i) {
    out += digits[b[i] >> 4];
    out += digits[b[i] & 15];
    out += (i % 16 == 15 || i + 1 == n) ? '\n' : ' ';
  }
  return out;
}

// Encoder output for the listed values must equal the dump.
void checkReencodes(const Dump& d, const uint8_t* encoded, size_t n) {
  if (n != d.bytes.size() || std::memcmp(encoded, d.bytes.data(), n) != 0) {
    const std::string msg = d.page + ": dump " + d.name +
                            " differs from the encoder output for the listed values; encoder gives:\n" +
                            hexOf(encoded, n);
    FAIL(msg.c_str());
  }
}

void checkStar(const Dump& d, const StarSample& e) {
  StarSample s{};
  CHECK_REJECT_TEXT(Reject::None, decodeStarSample(d.bytes.data(), d.bytes.size(), s), d.name);
  CHECK_TEXT(s.head == e.head, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.seq_count, s.seq_count, d.name.c_str());
  CHECK_TEXT(sameBits(e.t_s, s.t_s), d.name.c_str());
  CHECK_TEXT(sameBits(e.q_j2000_from_sensor.w, s.q_j2000_from_sensor.w), d.name.c_str());
  CHECK_TEXT(sameBits(e.q_j2000_from_sensor.x, s.q_j2000_from_sensor.x), d.name.c_str());
  CHECK_TEXT(sameBits(e.q_j2000_from_sensor.y, s.q_j2000_from_sensor.y), d.name.c_str());
  CHECK_TEXT(sameBits(e.q_j2000_from_sensor.z, s.q_j2000_from_sensor.z), d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.status, s.status, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.stars_tracked, s.stars_tracked, d.name.c_str());
  uint8_t b[kStarSampleBytes];
  checkReencodes(d, b, encodeStarSample(e, b, sizeof b));
}

void checkGps(const Dump& d, const GpsFix& e) {
  GpsFix g{};
  CHECK_REJECT_TEXT(Reject::None, decodeGpsFix(d.bytes.data(), d.bytes.size(), g), d.name);
  UNSIGNED_LONGS_EQUAL_TEXT(e.seq_count, g.seq_count, d.name.c_str());
  CHECK_TEXT(sameBits(e.t_s, g.t_s), d.name.c_str());
  for (int i = 0; i < 3; ++i) {
    CHECK_TEXT(sameBits(e.r_ecef_m[i], g.r_ecef_m[i]), d.name.c_str());
    CHECK_TEXT(sameBits(e.v_ecef_m_s[i], g.v_ecef_m_s[i]), d.name.c_str());
  }
  UNSIGNED_LONGS_EQUAL_TEXT(e.status, g.status, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.sats_used, g.sats_used, d.name.c_str());
  uint8_t b[kGpsFixBytes];
  checkReencodes(d, b, encodeGpsFix(e, b, sizeof b));
}

void checkAttitude(const Dump& d, const AttitudeTm& e) {
  AttitudeTm a{};
  CHECK_REJECT_TEXT(Reject::None, decodeAttitudeTm(d.bytes.data(), d.bytes.size(), a), d.name);
  UNSIGNED_LONGS_EQUAL_TEXT(e.seq_count, a.seq_count, d.name.c_str());
  CHECK_TEXT(sameBits(e.t_s, a.t_s), d.name.c_str());
  CHECK_TEXT(sameBits(e.q_j2000_from_cam.w, a.q_j2000_from_cam.w), d.name.c_str());
  CHECK_TEXT(sameBits(e.q_j2000_from_cam.x, a.q_j2000_from_cam.x), d.name.c_str());
  CHECK_TEXT(sameBits(e.q_j2000_from_cam.y, a.q_j2000_from_cam.y), d.name.c_str());
  CHECK_TEXT(sameBits(e.q_j2000_from_cam.z, a.q_j2000_from_cam.z), d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.mode, a.mode, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.flags, a.flags, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.table_id, a.table_id, d.name.c_str());
  CHECK_TEXT(sameBits(e.phase_rad, a.phase_rad), d.name.c_str());
  uint8_t b[kAttitudeTmBytes];
  checkReencodes(d, b, encodeAttitudeTm(e, b, sizeof b));
}

void checkDiagnostics(const Dump& d, const DiagnosticsTm& e) {
  DiagnosticsTm t{};
  CHECK_REJECT_TEXT(Reject::None, decodeDiagnosticsTm(d.bytes.data(), d.bytes.size(), t), d.name);
  UNSIGNED_LONGS_EQUAL_TEXT(e.seq_count, t.seq_count, d.name.c_str());
  CHECK_TEXT(sameBits(e.t_s, t.t_s), d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.mode, t.mode, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.iba_valid_mask, t.iba_valid_mask, d.name.c_str());
  for (int i = 0; i < 3; ++i) {
    CHECK_TEXT(sameBits(e.iba_deviation_rad[i], t.iba_deviation_rad[i]), d.name.c_str());
    CHECK_TEXT(sameBits(e.internal_correction_rad[i], t.internal_correction_rad[i]), d.name.c_str());
    CHECK_TEXT(sameBits(e.external_correction_rad[i], t.external_correction_rad[i]), d.name.c_str());
  }
  for (int i = 0; i < kDiagAcceptedSlots; ++i) {
    UNSIGNED_LONGS_EQUAL_TEXT(e.accepted[i], t.accepted[i], d.name.c_str());
  }
  for (int i = 0; i < kDiagRejectSlots; ++i) {
    UNSIGNED_LONGS_EQUAL_TEXT(e.rejected[i], t.rejected[i], d.name.c_str());
  }
  uint8_t b[kDiagnosticsTmBytes];
  checkReencodes(d, b, encodeDiagnosticsTm(e, b, sizeof b));
}

// The service's packets: decode, compare the fields the page lists, re-encode.
void checkTc(const Dump& d, const TableCommand& e) {
  TableCommand c{};
  CHECK_REJECT_TEXT(Reject::None, decodeTableCommand(d.bytes.data(), d.bytes.size(), c), d.name);
  CHECK_TEXT(c.code == e.code, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.seq_count, c.seq_count, d.name.c_str());
  CHECK_TEXT(sameBits(e.t_s, c.t_s), d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.table_id, c.table_id, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.image_length, c.image_length, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.offset, c.offset, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.length, c.length, d.name.c_str());
  CHECK_TEXT(e.length == 0 || std::memcmp(e.data, c.data, e.length) == 0, d.name.c_str());
  CHECK_TEXT(c.activation == e.activation && sameBits(e.activate_at_gps_s, c.activate_at_gps_s),
             d.name.c_str());
  CHECK_TEXT(c.dump_which == e.dump_which, d.name.c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(e.dump_segment_bytes, c.dump_segment_bytes, d.name.c_str());
  uint8_t b[kMaxTcBytes];
  checkReencodes(d, b, encodeTableCommand(e, b, sizeof b));
}

void checkAck(const Dump& d, const AckTm& e) {
  AckTm a{};
  CHECK_REJECT_TEXT(Reject::None, decodeAckTm(d.bytes.data(), d.bytes.size(), a), d.name);
  CHECK_TEXT(a.seq_count == e.seq_count && sameBits(a.t_s, e.t_s) && a.tc_seq_count == e.tc_seq_count &&
                 a.command == e.command && a.reason == e.reason && a.detail == e.detail,
             d.name.c_str());
  uint8_t b[kAckTmBytes];
  checkReencodes(d, b, encodeAckTm(e, b, sizeof b));
}

void checkEvent(const Dump& d, const EventTm& e) {
  EventTm v{};
  CHECK_REJECT_TEXT(Reject::None, decodeEventTm(d.bytes.data(), d.bytes.size(), v), d.name);
  CHECK_TEXT(v.seq_count == e.seq_count && sameBits(v.t_s, e.t_s) && v.event.id == e.event.id &&
                 v.event.detail == e.event.detail && v.event.table_id == e.event.table_id &&
                 v.event.aux == e.event.aux,
             d.name.c_str());
  uint8_t b[kEventTmBytes];
  checkReencodes(d, b, encodeEventTm(e, b, sizeof b));
}

void checkStatus(const Dump& d, const StatusTm& e) {
  StatusTm v{};
  CHECK_REJECT_TEXT(Reject::None, decodeStatusTm(d.bytes.data(), d.bytes.size(), v), d.name);
  const TableServiceStatus& x = e.status;
  const TableServiceStatus& y = v.status;
  CHECK_TEXT(v.seq_count == e.seq_count && sameBits(v.t_s, e.t_s), d.name.c_str());
  CHECK_TEXT(x.active_table_id == y.active_table_id && x.has_active == y.has_active &&
                 x.active_expired == y.active_expired && x.buffer_state == y.buffer_state &&
                 x.inactive_table_id == y.inactive_table_id &&
                 x.inactive_image_length == y.inactive_image_length &&
                 x.inactive_bytes_loaded == y.inactive_bytes_loaded &&
                 x.activation_pending == y.activation_pending && x.pending_mode == y.pending_mode &&
                 sameBits(x.pending_at_gps_s, y.pending_at_gps_s) && x.store_status == y.store_status &&
                 x.store_sequence == y.store_sequence && x.tc_accepted == y.tc_accepted &&
                 x.tc_rejected == y.tc_rejected && x.last_table_status == y.last_table_status,
             d.name.c_str());
  uint8_t b[kStatusTmBytes];
  checkReencodes(d, b, encodeStatusTm(e, b, sizeof b));
}

void checkDumpTm(const Dump& d, const DumpTm& e) {
  DumpTm v{};
  CHECK_REJECT_TEXT(Reject::None, decodeDumpTm(d.bytes.data(), d.bytes.size(), v), d.name);
  CHECK_TEXT(v.seq_count == e.seq_count && sameBits(v.t_s, e.t_s) && v.which == e.which &&
                 v.table_id == e.table_id && v.image_length == e.image_length &&
                 v.offset == e.offset && v.length == e.length &&
                 std::memcmp(v.data, e.data, e.length) == 0,
             d.name.c_str());
  uint8_t b[kMaxDumpTmBytes];
  checkReencodes(d, b, encodeDumpTm(e, b, sizeof b));
}

template <typename Table, size_t N, typename Check>
bool checkAgainst(const Dump& d, const Table (&table)[N], Check check, std::set<std::string>& used) {
  for (size_t i = 0; i < N; ++i) {
    if (d.name == table[i].name) {
      check(d, table[i].value);
      used.insert(d.name);
      return true;
    }
  }
  return false;
}

}  // namespace

TEST_GROUP(IcdDumps){};

TEST(IcdDumps, EveryCodecDumpDecodesToTheListedValues) {
  const std::vector<Page> pages = readIcdPages();
  CHECK_TEXT(!pages.empty(), "no docs/icd/*.md found under LFE_SOURCE_DIR");
  std::set<std::string> names;
  std::set<std::string> used;
  int codec_dumps = 0;
  for (const Page& page : pages) {
    const std::vector<Dump> dumps = extractDumps(page.file, page.text);
    for (const Dump& d : dumps) {
      CHECK_TEXT(names.insert(d.name).second, (page.file + ": dump name used twice: " + d.name).c_str());
      const bool ours = startsWith(d.name, "star-sensor-") || startsWith(d.name, "gps-") ||
                        startsWith(d.name, "tm-attitude-") || startsWith(d.name, "tm-diagnostics-") ||
                        startsWith(d.name, "tc-") || startsWith(d.name, "tm-ack-") ||
                        startsWith(d.name, "tm-event-") || startsWith(d.name, "tm-status-") ||
                        startsWith(d.name, "tm-table-dump-");
      if (!ours) continue;  // another owner's dump
      ++codec_dumps;
      STRCMP_EQUAL_TEXT("", d.format_error.c_str(), (page.file + ": " + d.name).c_str());
      bool known = false;
      if (startsWith(d.name, "star-sensor-")) known = checkAgainst(d, kStarExpect, checkStar, used);
      if (startsWith(d.name, "gps-")) known = checkAgainst(d, kGpsExpect, checkGps, used);
      if (startsWith(d.name, "tm-attitude-")) known = checkAgainst(d, kAttitudeExpect, checkAttitude, used);
      if (startsWith(d.name, "tm-diagnostics-")) {
        known = checkAgainst(d, kDiagnosticsExpect, checkDiagnostics, used);
      }
      if (startsWith(d.name, "tc-")) known = checkAgainst(d, kTcExpect, checkTc, used);
      if (startsWith(d.name, "tm-ack-")) known = checkAgainst(d, kAckExpect, checkAck, used);
      if (startsWith(d.name, "tm-event-")) known = checkAgainst(d, kEventExpect, checkEvent, used);
      if (startsWith(d.name, "tm-status-")) known = checkAgainst(d, kStatusExpect, checkStatus, used);
      if (startsWith(d.name, "tm-table-dump-")) known = checkAgainst(d, kDumpTmExpect, checkDumpTm, used);
      if (!known) {
        FAIL((page.file + ": dump " + d.name + " has no expected values in test_icd_dumps.cpp").c_str());
      }
    }
  }
  // Every hard-coded expectation has its dump in the docs (no silent removal from a page).
  for (const auto& e : kStarExpect) CHECK_TEXT(used.count(e.name) == 1, e.name);
  for (const auto& e : kGpsExpect) CHECK_TEXT(used.count(e.name) == 1, e.name);
  for (const auto& e : kAttitudeExpect) CHECK_TEXT(used.count(e.name) == 1, e.name);
  for (const auto& e : kDiagnosticsExpect) CHECK_TEXT(used.count(e.name) == 1, e.name);
  for (const auto& e : kTcExpect) CHECK_TEXT(used.count(e.name) == 1, e.name);
  for (const auto& e : kAckExpect) CHECK_TEXT(used.count(e.name) == 1, e.name);
  for (const auto& e : kEventExpect) CHECK_TEXT(used.count(e.name) == 1, e.name);
  for (const auto& e : kStatusExpect) CHECK_TEXT(used.count(e.name) == 1, e.name);
  for (const auto& e : kDumpTmExpect) CHECK_TEXT(used.count(e.name) == 1, e.name);
  CHECK_TRUE(codec_dumps >= 17);
}

// Each packet page carries a dump of its own packet.
TEST(IcdDumps, EachPacketPageHasItsOwnDump) {
  struct Need {
    const char* file;
    const char* prefix;
  };
  const Need needs[] = {{"star-sensor-packet.md", "star-sensor-"},
                        {"gps-packet.md", "gps-"},
                        {"tm-packets.md", "tm-attitude-"},
                        {"tm-packets.md", "tm-diagnostics-"},
                        {"telecommands.md", "tc-load-"},
                        {"telecommands.md", "tc-validate-"},
                        {"telecommands.md", "tc-activate-"},
                        {"telecommands.md", "tc-abort-"},
                        {"telecommands.md", "tc-dump-"},
                        {"telecommands.md", "tc-status-"},
                        {"telecommands.md", "tm-ack-"},
                        {"telecommands.md", "tm-event-"},
                        {"telecommands.md", "tm-status-"},
                        {"telecommands.md", "tm-table-dump-"}};
  const std::vector<Page> pages = readIcdPages();
  for (const Need& need : needs) {
    bool found = false;
    for (const Page& page : pages) {
      if (page.file != need.file) continue;
      for (const Dump& d : extractDumps(page.file, page.text)) found = found || startsWith(d.name, need.prefix);
    }
    CHECK_TEXT(found, (std::string(need.file) + " has no " + need.prefix + "* dump").c_str());
  }
}

// The extractor itself: indented examples are not dumps, format errors are seen.
TEST(IcdDumps, ExtractorFollowsTheDumpFormat) {
  const std::string text =
      "text\n    ```hex star-sensor-indented\n    00\n    ```\n"
      "```hex gps-x\n00 01 02 03 04 05 06 07 08 09 0a 0b 0c 0d 0e 0f\n10 11\n```\n"
      "```hex tm-attitude-bad\n00 1\n```\n"
      "```hex tm-diagnostics-upper\nAB\n```\n";
  const std::vector<Dump> dumps = extractDumps("t.md", text);
  LONGS_EQUAL(3, dumps.size());
  STRCMP_EQUAL("gps-x", dumps[0].name.c_str());
  LONGS_EQUAL(18, dumps[0].bytes.size());
  UNSIGNED_LONGS_EQUAL(0x11, dumps[0].bytes[17]);
  STRCMP_EQUAL("", dumps[0].format_error.c_str());
  CHECK_FALSE(dumps[1].format_error.empty());
  CHECK_FALSE(dumps[2].format_error.empty());
}

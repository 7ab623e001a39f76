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
                        startsWith(d.name, "tm-attitude-") || startsWith(d.name, "tm-diagnostics-");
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
  CHECK_TRUE(codec_dumps >= 4);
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
                        {"tm-packets.md", "tm-diagnostics-"}};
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

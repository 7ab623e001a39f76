// Replay CSV rows (ground/replay/replay.hpp): the printf-free formatter writes exactly what the printf
// formats it replaced write ("%.6f" time, "%.17g" values, "%016" PRIx64 bit patterns, "%u",
// "0x%04x"), so a decimal or hex replay CSV does not change with it (GLD-001 checks the hex one on
// the golden recording; this checks both on values the recording never holds).
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "replay/replay.hpp"
#include "model/fourier.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

// The row as the replay wrote it with snprintf (before the formatter), kept as the reference.
// One difference: the old row cut a "%.6f" time at 63 octets (|t| > 1e56 s, which no replay
// epoch reaches: they come from CUC tags < 2^32 s); the reference here, like the formatter, does
// not.
void refDouble(std::string& s, double v, bool hex, double scale) {
  char b[40];
  if (hex) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    std::snprintf(b, sizeof b, ",%016" PRIx64, bits);
  } else {
    std::snprintf(b, sizeof b, ",%.17g", v * scale);
  }
  s += b;
}

std::string refRow(const lfe::CycleOutput& o, bool hex) {
  const double to_arcsec = 1.0 / lfe::kRadPerArcsec;
  std::string s;
  char b[400];
  if (hex) {
    uint64_t bits;
    std::memcpy(&bits, &o.t_s, sizeof bits);
    std::snprintf(b, sizeof b, "%016" PRIx64, bits);
  } else {
    std::snprintf(b, sizeof b, "%.6f", o.t_s);
  }
  s += b;
  refDouble(s, o.q_j2000_from_cam.w, hex, 1.0);
  refDouble(s, o.q_j2000_from_cam.x, hex, 1.0);
  refDouble(s, o.q_j2000_from_cam.y, hex, 1.0);
  refDouble(s, o.q_j2000_from_cam.z, hex, 1.0);
  std::snprintf(b, sizeof b, ",%u,0x%04x,%u", static_cast<unsigned>(o.mode), o.flags, o.table_id);
  s += b;
  refDouble(s, o.phase_rad, hex, 1.0);
  std::snprintf(b, sizeof b, ",%u,%u", o.extrapolated_mask, o.iba_valid_mask);
  s += b;
  for (double v : o.iba_deviation_rad) refDouble(s, v, hex, to_arcsec);
  for (double v : o.internal_correction_rad) refDouble(s, v, hex, to_arcsec);
  for (double v : o.external_correction_rad) refDouble(s, v, hex, to_arcsec);
  return s + "\n";
}

// Doubles of every kind: random bit patterns (any exponent, subnormals, quiet NaNs with payloads),
// the special values, values of the replay's own ranges, and integers / halves (ties).
double anyDouble(std::mt19937_64& rng) {
  static const double special[] = {0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, 5e-324, -5e-324,
                                   std::numeric_limits<double>::max(),
                                   std::numeric_limits<double>::min(),
                                   std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::quiet_NaN(),
                                   -std::numeric_limits<double>::quiet_NaN(),
                                   1400000000.0, 1400000000.05, 0.1, 2.5e-7, 123456789012345678.0};
  const uint64_t r = rng();
  switch (r % 5u) {
    case 0: {
      // A signalling NaN is made quiet: a compiler may quieten one wherever it copies a double
      // through the FPU (clang-14 does in this test), and the board's outputs are results of
      // arithmetic, which are never signalling.
      double v;
      uint64_t bits = rng();
      const bool nan = (bits & 0x7FF0000000000000ULL) == 0x7FF0000000000000ULL &&
                       (bits & 0x000FFFFFFFFFFFFFULL) != 0u;
      if (nan) bits |= 0x0008000000000000ULL;
      std::memcpy(&v, &bits, sizeof v);
      return v;
    }
    case 1:
      return special[(r >> 8) % (sizeof special / sizeof special[0])];
    case 2:
      return std::ldexp(static_cast<double>(static_cast<int64_t>(rng()) >> 11), -60);  // |v| < 8
    case 3:
      return 1.4e9 + static_cast<double>(rng() % 1000000000u) * 1e-3;  // GPS epochs
    default:
      return static_cast<double>(static_cast<int64_t>(rng() % 2000001u) - 1000000) / 2.0;
  }
}

lfe::CycleOutput anyOutput(std::mt19937_64& rng) {
  lfe::CycleOutput o{};
  o.t_s = anyDouble(rng);
  o.q_j2000_from_cam = {anyDouble(rng), anyDouble(rng), anyDouble(rng), anyDouble(rng)};
  o.mode = static_cast<lfe::Mode>(rng() % 8u);
  o.flags = static_cast<uint16_t>(rng());
  o.table_id = static_cast<uint16_t>(rng());
  o.phase_rad = anyDouble(rng);
  o.extrapolated_mask = static_cast<uint8_t>(rng());
  o.iba_valid_mask = static_cast<uint8_t>(rng());
  for (double& v : o.iba_deviation_rad) v = anyDouble(rng);
  for (double& v : o.internal_correction_rad) v = anyDouble(rng);
  for (double& v : o.external_correction_rad) v = anyDouble(rng);
  return o;
}

}  // namespace

TEST_GROUP(CsvFormat){};

// GLD-001 (the CSV does not change): 10,000 random rows, decimal and hex, byte for byte.
TEST(CsvFormat, RowsEqualThePrintfFormats) {
  std::mt19937_64 rng(86400);
  char buf[lfe::sim::kCsvRowMaxBytes];
  for (int i = 0; i < 10000; ++i) {
    const lfe::CycleOutput o = anyOutput(rng);
    for (bool hex : {false, true}) {
      const std::string want = refRow(o, hex);
      const size_t n = lfe::sim::formatCsvRow(o, hex, buf);
      CHECK(n < sizeof buf);
      STRCMP_EQUAL(want.c_str(), std::string(buf, n).c_str());
      STRCMP_EQUAL(want.c_str(), lfe::sim::csvRow(o, hex).c_str());
    }
  }
}

// The longest possible row (every double at its longest decimal form) fits the documented bound.
TEST(CsvFormat, LongestRowFitsTheBound) {
  lfe::CycleOutput o{};
  const double longest = -1.2345678901234567e-308;
  o.t_s = -std::numeric_limits<double>::max();  // "%.6f": 309 digits + sign + ".000000"
  o.q_j2000_from_cam = {longest, longest, longest, longest};
  o.mode = static_cast<lfe::Mode>(7);
  o.flags = 0xFFFF;
  o.table_id = 0xFFFF;
  o.phase_rad = longest;
  o.extrapolated_mask = 0xFF;
  o.iba_valid_mask = 0xFF;
  for (double& v : o.iba_deviation_rad) v = longest;
  for (double& v : o.internal_correction_rad) v = longest;
  for (double& v : o.external_correction_rad) v = longest;
  char buf[lfe::sim::kCsvRowMaxBytes];
  const size_t n = lfe::sim::formatCsvRow(o, false, buf);
  CHECK(n < sizeof buf);
  STRCMP_EQUAL(refRow(o, false).c_str(), std::string(buf, n).c_str());
}

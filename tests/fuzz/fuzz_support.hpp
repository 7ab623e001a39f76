// Shared by the fuzz targets (docs/design/verification.md). Each target is one file
// fuzz_<name>.cpp defining LLVMFuzzerTestOneInput: built with libFuzzer in the fuzz preset, and
// with replay_main.cpp (runs the function over the seed files) in every other build, so the
// properties are also checked by `make test` and `make asan-test` on the committed seeds.
//
// FUZZ_CHECK(cond): a property of the code under test. A violation prints the property and
// aborts, which libFuzzer reports as a crash and keeps as an artifact.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "common/types.hpp"

#define FUZZ_CHECK(cond)                                                              \
  do {                                                                                \
    if (!(cond)) {                                                                    \
      std::fprintf(stderr, "%s:%d: property violated: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                   \
    }                                                                                 \
  } while (0)

namespace lfe::fuzz {

// The decoders' contract (hal/codec/packets.hpp): a reason inside the enum, and the output
// written only on acceptance. Sentinel: a byte pattern no decoder writes as a whole struct.
constexpr uint8_t kSentinel = 0xA5u;

template <typename T>
void fillSentinel(T& v) {
  std::memset(static_cast<void*>(&v), kSentinel, sizeof v);
}

template <typename T>
bool isSentinel(const T& v) {
  const auto* p = reinterpret_cast<const uint8_t*>(&v);
  for (size_t i = 0; i < sizeof v; ++i) {
    if (p[i] != kSentinel) return false;
  }
  return true;
}

inline bool rejectInEnum(Reject r) { return static_cast<int>(r) < kRejectCount; }

inline uint64_t bitsOf(double v) {
  uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

inline bool sameBits(double a, double b) { return bitsOf(a) == bitsOf(b); }

}  // namespace lfe::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

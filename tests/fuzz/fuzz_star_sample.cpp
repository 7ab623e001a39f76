// Fuzz target: star-sensor sample decoder (docs/icd/star-sensor-packet.md); properties in
// fuzz_packet.hpp, plus: an accepted sample has a finite quaternion within the norm tolerance and
// a head A, B or C.
#include <cmath>

#include "fuzz_packet.hpp"

namespace {

struct StarCodec {
  using Type = lfe::StarSample;
  static constexpr size_t kBytes = lfe::hal::kStarSampleBytes;
  static lfe::Reject decode(const uint8_t* b, size_t n, Type& out) {
    const lfe::Reject r = lfe::hal::decodeStarSample(b, n, out);
    if (r == lfe::Reject::None) {
      const lfe::WireQuat& q = out.q_j2000_from_sensor;
      const double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
      FUZZ_CHECK(std::fabs(norm - 1.0) <= lfe::hal::kQuatNormTolerance);
      FUZZ_CHECK(static_cast<int>(out.head) < lfe::kHeadCount);
      FUZZ_CHECK((out.status & ~lfe::star_status::kDefinedMask) == 0u);
    }
    return r;
  }
  static size_t encode(const Type& in, uint8_t* b, size_t cap) {
    return lfe::hal::encodeStarSample(in, b, cap);
  }
  static bool same(const Type& a, const Type& b) {
    return a.head == b.head && a.seq_count == b.seq_count && lfe::fuzz::sameBits(a.t_s, b.t_s) &&
           lfe::fuzz::sameQuat(a.q_j2000_from_sensor, b.q_j2000_from_sensor) &&
           a.status == b.status && a.stars_tracked == b.stars_tracked;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lfe::fuzz::checkPacket<StarCodec>(data, size);
  return 0;
}

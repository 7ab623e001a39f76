// Fuzz target: corrected-attitude TM decoder (docs/icd/tm-packets.md); properties in
// fuzz_packet.hpp, plus: accepted mode and flags use defined bits only.
#include "fuzz_packet.hpp"

namespace {

struct AttitudeCodec {
  using Type = lfe::hal::AttitudeTm;
  static constexpr size_t kBytes = lfe::hal::kAttitudeTmBytes;
  static lfe::Reject decode(const uint8_t* b, size_t n, Type& out) {
    const lfe::Reject r = lfe::hal::decodeAttitudeTm(b, n, out);
    if (r == lfe::Reject::None) {
      FUZZ_CHECK((out.mode & ~lfe::hal::kModeMask) == 0u);
      FUZZ_CHECK((out.flags & ~lfe::hal::kOutFlagsDefinedMask) == 0u);
    }
    return r;
  }
  static size_t encode(const Type& in, uint8_t* b, size_t cap) {
    return lfe::hal::encodeAttitudeTm(in, b, cap);
  }
  static bool same(const Type& a, const Type& b) {
    return a.seq_count == b.seq_count && lfe::fuzz::sameBits(a.t_s, b.t_s) &&
           lfe::fuzz::sameQuat(a.q_j2000_from_cam, b.q_j2000_from_cam) && a.mode == b.mode &&
           a.flags == b.flags && a.table_id == b.table_id &&
           lfe::fuzz::sameBits(a.phase_rad, b.phase_rad);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lfe::fuzz::checkPacket<AttitudeCodec>(data, size);
  return 0;
}

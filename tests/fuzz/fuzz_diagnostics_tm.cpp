// Fuzz target: diagnostics TM decoder (docs/icd/tm-packets.md); properties in fuzz_packet.hpp,
// plus: accepted mode and IBA mask use defined bits only, and the None counter and the counters
// of reject codes not yet defined are 0.
#include "fuzz_packet.hpp"

namespace {

struct DiagnosticsCodec {
  using Type = lfe::hal::DiagnosticsTm;
  static constexpr size_t kBytes = lfe::hal::kDiagnosticsTmBytes;
  static lfe::Reject decode(const uint8_t* b, size_t n, Type& out) {
    const lfe::Reject r = lfe::hal::decodeDiagnosticsTm(b, n, out);
    if (r == lfe::Reject::None) {
      FUZZ_CHECK((out.mode & ~lfe::hal::kModeMask) == 0u);
      FUZZ_CHECK((out.iba_valid_mask & ~lfe::hal::kIbaValidMaskDefined) == 0u);
      FUZZ_CHECK(out.rejected[0] == 0u);
      for (int i = lfe::kRejectCount; i < lfe::hal::kDiagRejectSlots; ++i) {
        FUZZ_CHECK(out.rejected[i] == 0u);
      }
    }
    return r;
  }
  static size_t encode(const Type& in, uint8_t* b, size_t cap) {
    return lfe::hal::encodeDiagnosticsTm(in, b, cap);
  }
  static bool same(const Type& a, const Type& b) {
    using lfe::fuzz::sameArray;
    return a.seq_count == b.seq_count && lfe::fuzz::sameBits(a.t_s, b.t_s) && a.mode == b.mode &&
           a.iba_valid_mask == b.iba_valid_mask &&
           sameArray(a.iba_deviation_rad, b.iba_deviation_rad) &&
           sameArray(a.internal_correction_rad, b.internal_correction_rad) &&
           sameArray(a.external_correction_rad, b.external_correction_rad) &&
           sameArray(a.accepted, b.accepted) && sameArray(a.rejected, b.rejected);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lfe::fuzz::checkPacket<DiagnosticsCodec>(data, size);
  return 0;
}

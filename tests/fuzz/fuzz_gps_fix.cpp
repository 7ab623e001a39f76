// Fuzz target: GPS navigation decoder (docs/icd/gps-packet.md); properties in fuzz_packet.hpp,
// plus: an accepted fix has |r| in [6.2e6, 8.4e6] m and |v| <= 1e4 m/s, finite.
#include <cmath>

#include "fuzz_packet.hpp"

namespace {

double norm3(const double (&v)[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

struct GpsCodec {
  using Type = lfe::GpsFix;
  static constexpr size_t kBytes = lfe::hal::kGpsFixBytes;
  static lfe::Reject decode(const uint8_t* b, size_t n, Type& out) {
    const lfe::Reject r = lfe::hal::decodeGpsFix(b, n, out);
    if (r == lfe::Reject::None) {
      const double radius_m = norm3(out.r_ecef_m);
      FUZZ_CHECK(radius_m >= lfe::hal::kGpsRadiusMin_m && radius_m <= lfe::hal::kGpsRadiusMax_m);
      FUZZ_CHECK(norm3(out.v_ecef_m_s) <= lfe::hal::kGpsSpeedMax_m_s);
      FUZZ_CHECK((out.status & ~lfe::gps_status::kDefinedMask) == 0u);
    }
    return r;
  }
  static size_t encode(const Type& in, uint8_t* b, size_t cap) {
    return lfe::hal::encodeGpsFix(in, b, cap);
  }
  static bool same(const Type& a, const Type& b) {
    return a.seq_count == b.seq_count && lfe::fuzz::sameBits(a.t_s, b.t_s) &&
           lfe::fuzz::sameArray(a.r_ecef_m, b.r_ecef_m) &&
           lfe::fuzz::sameArray(a.v_ecef_m_s, b.v_ecef_m_s) && a.status == b.status &&
           a.sats_used == b.sats_used;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lfe::fuzz::checkPacket<GpsCodec>(data, size);
  return 0;
}

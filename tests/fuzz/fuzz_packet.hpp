// The property check shared by the four mission-packet decoder targets (hal/codec/packets.hpp).
//
// For an input of any length, the decoder under test:
//  P1 returns a reason inside lfe::Reject and one a decoder can give (never SensorInvalid,
//     OutOfOrder, Stale: those are the on-board checks');
//  P2 leaves its output untouched unless it accepts;
//  P3 accepts only a buffer of exactly the packet's fixed size;
//  P4 on acceptance: the encoder writes the same fixed size, and the re-encoded packet decodes to
//     the bit-identical struct (except for a CUC that decodes to 2^32 s, which the encoder
//     refuses: fuzz_cuc.cpp C1); the bytes are identical to the input whenever the input's CUC is
//     the one the decoded time encodes to (always for coarse < 2^29 s, docs: codec/cuc.hpp), and
//     otherwise differ only in the CUC and the CRC;
//  P5 the encoder refuses a buffer one octet short (returns 0);
//  P6 at most one of the four decoders accepts any input (disjoint APIDs).
// Each input runs twice: as given, and with its last two octets replaced by the CRC-16 of the
// rest, so the checks behind the CRC (steps 7-9 of the decoder check order) are reached by
// mutations that did not also solve the CRC.
#pragma once

#include <type_traits>
#include <vector>

#include "codec/crc16.hpp"
#include "codec/cuc.hpp"
#include "codec/packets.hpp"
#include "codec/space_packet.hpp"
#include "fuzz_support.hpp"

namespace lfe::fuzz {

inline bool isDecoderReason(Reject r) {
  return rejectInEnum(r) && r != Reject::SensorInvalid && r != Reject::OutOfOrder &&
         r != Reject::Stale;
}

inline int acceptingDecoders(const uint8_t* data, size_t size) {
  StarSample star{};
  GpsFix gps{};
  hal::AttitudeTm att{};
  hal::DiagnosticsTm diag{};
  return (hal::decodeStarSample(data, size, star) == Reject::None ? 1 : 0) +
         (hal::decodeGpsFix(data, size, gps) == Reject::None ? 1 : 0) +
         (hal::decodeAttitudeTm(data, size, att) == Reject::None ? 1 : 0) +
         (hal::decodeDiagnosticsTm(data, size, diag) == Reject::None ? 1 : 0);
}

// Codec: struct T, Reject decode(const uint8_t*, size_t, T&), size_t encode(const T&, uint8_t*,
// size_t), bool same(const T&, const T&) comparing every field bit for bit; kBytes fixed size.
template <typename Codec>
void checkPacketOnce(const uint8_t* data, size_t size) {
  using T = typename Codec::Type;
  T out;
  fillSentinel(out);
  const Reject r = Codec::decode(data, size, out);
  FUZZ_CHECK(isDecoderReason(r));                       // P1
  FUZZ_CHECK(acceptingDecoders(data, size) <= 1);       // P6
  if (r != Reject::None) {
    FUZZ_CHECK(isSentinel(out));                        // P2
    return;
  }
  FUZZ_CHECK(size == Codec::kBytes);                    // P3
  uint8_t buf[Codec::kBytes];
  if (out.t_s == 4294967296.0) {
    // The one time a CUC decodes to that no CUC holds (fuzz_cuc.cpp C1): not re-encodable.
    FUZZ_CHECK(Codec::encode(out, buf, Codec::kBytes) == 0u);
    return;
  }
  FUZZ_CHECK(Codec::encode(out, buf, Codec::kBytes - 1u) == 0u);        // P5
  FUZZ_CHECK(Codec::encode(out, buf, Codec::kBytes) == Codec::kBytes);  // P4
  T again;
  fillSentinel(again);
  FUZZ_CHECK(Codec::decode(buf, Codec::kBytes, again) == Reject::None);
  FUZZ_CHECK(Codec::same(out, again));
  uint32_t coarse = 0;
  uint32_t fine = 0;
  FUZZ_CHECK(hal::trySecondsToCuc(out.t_s, coarse, fine));
  const uint32_t in_coarse = hal::getU32(data + hal::kCucOffset);
  const bool canonical = coarse == in_coarse && fine == hal::getU24(data + hal::kCucOffset + 4u);
  if (canonical) {
    FUZZ_CHECK(std::memcmp(buf, data, Codec::kBytes) == 0);
  } else {
    FUZZ_CHECK(in_coarse >= (1u << 29));
    FUZZ_CHECK(std::memcmp(buf, data, hal::kCucOffset) == 0);
    FUZZ_CHECK(std::memcmp(buf + hal::kPayloadOffset, data + hal::kPayloadOffset,
                           Codec::kBytes - hal::kPayloadOffset - hal::kCrcBytes) == 0);
  }
}

template <typename Codec>
void checkPacket(const uint8_t* data, size_t size) {
  checkPacketOnce<Codec>(data, size);
  if (size >= hal::kPrimaryHeaderBytes + hal::kCrcBytes) {
    std::vector<uint8_t> sealed(data, data + size);
    hal::putU16(sealed.data() + size - 2u, hal::crc16Ccitt(sealed.data(), size - 2u));
    checkPacketOnce<Codec>(sealed.data(), size);
  }
}

inline bool sameQuat(const WireQuat& a, const WireQuat& b) {
  return sameBits(a.w, b.w) && sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.z, b.z);
}

template <size_t N, typename V>
bool sameArray(const V (&a)[N], const V (&b)[N]) {
  for (size_t i = 0; i < N; ++i) {
    if constexpr (std::is_floating_point_v<V>) {
      if (!sameBits(a[i], b[i])) return false;
    } else {
      if (a[i] != b[i]) return false;
    }
  }
  return true;
}

}  // namespace lfe::fuzz

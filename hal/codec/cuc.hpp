// CCSDS Unsegmented Time Code (CUC, CCSDS 301.0-B-4 section 3.2) as carried in the secondary
// header of every packet of this mission (docs/icd/README.md, "Time").
//
// P-field: implicit (not on the wire). The value that would describe the code is 0x2F:
//   bit 7 = 0 (no extension), bits 6..4 = 010 (agency-defined epoch), bits 3..2 = 11 (4 coarse
//   octets), bits 1..0 = 11 (3 fine octets).
// T-field (7 octets, big-endian): coarse uint32 = whole seconds since the GPS epoch
//   1980-01-06T00:00:00 on the GPS time scale (no leap seconds), fine uint24 in units of 2^-24 s.
//
// Resolution 2^-24 s = 59.6 ns. Range [0, 2^32) s, i.e. 1980-01-06 to 2116-02-12 (GPS time).
//
// Round trip with the on-board time representation (double seconds since the GPS epoch):
//  * cucToSeconds is correctly rounded (coarse and fine * 2^-24 are exact doubles, one rounded
//    add). It is exact for coarse < 2^29 s (before 1997-01-09): 29 + 24 bits fit in 53. From
//    2^29 s on, a double holds 2^-23 s (2^30 s: 2^-22 s, 2^31 s: 2^-21 s) at best, so the low
//    fine bits are rounded (to nearest, ties to even).
//  * double -> CUC -> double is the identity for every t_s in [2^28 s, 2^32 s) (from 1988-07-08):
//    such a double is a multiple of 2^-24 s, so the encoder is exact and so is the decoder.
//    Below 2^28 s the encoder rounds to the nearest tick (|error| <= 2^-25 s) and the decoder
//    is exact, so double -> CUC -> double -> CUC is stable after the first encoding.
//  * CUC -> double -> CUC is the identity for coarse < 2^29 s.
//  Mission times (2020..2040 = 1.26e9..1.9e9 s) are in [2^30, 2^31): the wire time and the
//  double agree bit for bit in both directions whenever the CUC came from a double.
#pragma once

#include <cstdint>

namespace lfe::hal {

constexpr uint8_t kCucPField = 0x2Fu;          // implicit P-field (documentation only)
constexpr uint32_t kCucFineTicksPerS = 1u << 24;  // fine units per second
constexpr uint32_t kCucFineMask = 0x00FFFFFFu;

// t_s [s GPS since the GPS epoch] -> coarse [s], fine24 [2^-24 s], rounded to the nearest fine
// tick (ties upward) with the carry into coarse. Returns false, and sets coarse = fine24 = 0,
// when t_s is NaN, negative (-0.0 is accepted as 0), or rounds to 2^32 s or later.
bool trySecondsToCuc(double t_s, uint32_t& coarse, uint32_t& fine24);

// Same, saturating: NaN and negative times give (0, 0), times at or after 2^32 s give
// (0xFFFFFFFF, 0xFFFFFF). Encoders use trySecondsToCuc and refuse to write such times.
void secondsToCuc(double t_s, uint32_t& coarse, uint32_t& fine24);

// coarse [s] + fine24 (low 24 bits used) * 2^-24 s -> seconds, correctly rounded (see above).
double cucToSeconds(uint32_t coarse, uint32_t fine24);

}  // namespace lfe::hal

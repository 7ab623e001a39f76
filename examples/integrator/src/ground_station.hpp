// The ground's end of the uplink and the downlink, as much as the example needs: a small
// coefficient table, the telecommands that load, validate and activate it (the hal codec's
// encoder), and the decoding of everything the board sends down.
#pragma once

#include <cstddef>
#include <cstdint>

#include "board_ports.hpp"
#include "spacecraft.hpp"
#include "table/table.hpp"

namespace integrator {

constexpr uint16_t kTableId = 7;

// Reference pair BC; the sets AB, AC (three-head and two-head modes) and Ext (reference datum to
// camera), two harmonics in the argument of latitude, valid for a day from the start, covering
// the whole orbit. A few arcseconds, as Wang et al. report.
lfe::CoefficientTable exampleTable();

// Ext's correction [rad] (yaw, roll, pitch) at phase u: what the board must apply.
void externalCorrection(const lfe::CoefficientTable& table, double u_rad, double out_rad[3]);
// How far the board's correction may be from it [rad] per axis (docs/design/model.md MDL-004).
void externalBound(const lfe::CoefficientTable& table, double out_rad[3]);

// LOAD in two segments, VALIDATE, ACTIVATE at the next cycle: the TC packets onto the uplink.
// Returns the number of telecommands queued (0 when one did not encode or fit).
int uplinkTable(const uint8_t* image, size_t length, double release_t_s, UplinkLink& uplink);

// What came down in one boot.
struct Downlink {
  static constexpr int kMaxCycles = 256;
  int attitude = 0, diagnostics = 0, acks = 0, acks_refused = 0, events = 0, other = 0, bad = 0;
  bool activated = false, restored = false, store_failed = false;
  lfe::hal::AttitudeTm att[kMaxCycles];      // per cycle, in order
  lfe::hal::DiagnosticsTm diag[kMaxCycles];  // every Board::kDiagnosticsEvery cycles
};

// Takes every packet off the downlink and decodes it by its APID.
void receiveDownlink(DownlinkLink& link, Downlink& out);

}  // namespace integrator

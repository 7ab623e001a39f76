// True datum conversions from true installations, computed with fsw's attitude code (the same
// pair attitude and datum angles as the board and the ground fit), and their harmonic analysis.
#pragma once

#include <functional>

#include "common/eigen.hpp"
#include "io/mission.hpp"
#include "table/table.hpp"

namespace lfe::sim {

// The installations at one instant: q_body_from_sensor of heads A, B, C and q_body_from_cam.
struct TrueInstallation {
  Quat q_body_from_sensor[kHeadCount];
  Quat q_body_from_cam;
};

// Pair geometries and nominal installations of a mission (what the board configures).
class DatumTruth {
 public:
  DatumTruth(const Mission& mission, Pair reference);

  // angles[set][axis] [rad]: for the mode sets AB, AC, BC, A, B, C the rotation that maps that
  // mode's datum onto the reference datum, and for Ext the reference datum onto the camera, as the
  // board's table holds them (yaw, roll, pitch; docs/icd/coefficient-table.md). The ABC set is 0.
  // iba_rad[pair]: true inter-boresight angle minus nominal.
  void angles(const TrueInstallation& inst, double angles_rad[kSetCount][3],
              double iba_rad[kPairCount]) const;

  // q_body_from_ref: the reference pair's datum in the body frame for these head installations.
  Quat bodyFromReference(const Quat q_body_from_sensor[kHeadCount]) const;

  Pair reference() const { return reference_; }

 private:
  Pair reference_;
  Quat q_nominal_[kHeadCount];
  PairGeometry geometry_[kPairCount];
};

// Harmonic analysis (M = kMaxHarmonics, exact for band-limited inputs up to harmonic 31) of the
// datum conversions of installation(u) over one orbit, as a table: argument-of-latitude phase,
// sets AB, AC, BC, A, B, C (those other than the reference) and Ext. Window and id left to the caller.
// The coefficients are computed in double and rounded once to the table's binary32 (toCoefficient):
// the table the simulator writes is exactly the one the board applies.
CoefficientTable harmonicTable(const DatumTruth& truth,
                               const std::function<TrueInstallation(double u_rad)>& installation);

}  // namespace lfe::sim

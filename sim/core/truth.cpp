#include "core/truth.hpp"

#include <cmath>
#include <stdexcept>

#include "attitude/attitude.hpp"
#include "geometry/geometry.hpp"
#include "math/rotation.hpp"

namespace lfe::sim {

DatumTruth::DatumTruth(const Mission& mission, Pair reference) : reference_(reference) {
  Vec3 b[kHeadCount];
  for (int h = 0; h < kHeadCount; ++h) {
    q_nominal_[h] = math::toEigen(mission.compensator.q_body_from_sensor[h]).normalized();
    b[h] = math::boresightOf(q_nominal_[h]);
  }
  for (int p = 0; p < kPairCount; ++p) {
    if (!makePairGeometry(b[static_cast<int>(kPairFirst[p])], b[static_cast<int>(kPairSecond[p])],
                          geometry_[p])) {
      throw std::runtime_error("mission: a head pair is degenerate (parallel boresights)");
    }
  }
}

Quat DatumTruth::bodyFromReference(const Quat q_body_from_sensor[kHeadCount]) const {
  const int r = static_cast<int>(reference_);
  PairAttitude pa;
  pairAttitude(math::boresightOf(q_body_from_sensor[static_cast<int>(kPairFirst[r])]),
               math::boresightOf(q_body_from_sensor[static_cast<int>(kPairSecond[r])]), geometry_[r], pa);
  return pa.q_j2000_from_pair;  // "J2000" here is the body frame
}

void DatumTruth::angles(const TrueInstallation& inst, double out[kSetCount][3],
                        double iba_rad[kPairCount]) const {
  Vec3 b[kHeadCount];
  for (int h = 0; h < kHeadCount; ++h) b[h] = math::boresightOf(inst.q_body_from_sensor[h]);
  Quat q_body_from_pair[kPairCount];
  for (int p = 0; p < kPairCount; ++p) {
    PairAttitude pa;
    pairAttitude(b[static_cast<int>(kPairFirst[p])], b[static_cast<int>(kPairSecond[p])], geometry_[p], pa);
    q_body_from_pair[p] = pa.q_j2000_from_pair;  // "J2000" here is the body frame
    iba_rad[p] = pa.deviation_rad;
  }
  const Mat3 R_ref_from_body =
      q_body_from_pair[static_cast<int>(reference_)].toRotationMatrix().transpose();
  auto put = [&](SetId id, const Mat3& R) { math::datumAngles(R, out[static_cast<int>(id)]); };
  for (int p = 0; p < kPairCount; ++p) {
    put(static_cast<SetId>(p), R_ref_from_body * q_body_from_pair[p].toRotationMatrix());
  }
  for (int h = 0; h < kHeadCount; ++h) {
    put(static_cast<SetId>(3 + h),
        R_ref_from_body * (inst.q_body_from_sensor[h] * q_nominal_[h].conjugate()).toRotationMatrix());
  }
  for (int a = 0; a < 3; ++a) out[static_cast<int>(SetId::ABC)][a] = 0.0;
  put(SetId::Ext, inst.q_body_from_cam.toRotationMatrix().transpose() * R_ref_from_body.transpose());
}

CoefficientTable harmonicTable(const DatumTruth& truth,
                               const std::function<TrueInstallation(double u_rad)>& installation) {
  constexpr int kGrid = 64;
  CoefficientTable t{};
  t.reference = truth.reference();
  t.phase_source = PhaseSource::ArgumentOfLatitude;
  t.harmonics = kMaxHarmonics;
  t.ext_cover_start_rad = 0.0;
  t.ext_cover_length_rad = 2.0 * kPiHost;
  const SetId present[] = {SetId::AB, SetId::AC, SetId::BC, SetId::A, SetId::B, SetId::C, SetId::Ext};
  for (SetId id : present) {
    if (static_cast<int>(id) == static_cast<int>(truth.reference())) continue;  // identity
    t.set_mask = static_cast<uint8_t>(t.set_mask | (1u << static_cast<unsigned>(id)));
  }
  static double f[kSetCount][3][kGrid];
  for (int k = 0; k < kGrid; ++k) {
    const double u = 2.0 * kPiHost * k / kGrid;
    double ang[kSetCount][3];
    double iba[kPairCount];
    truth.angles(installation(u), ang, iba);
    for (int s = 0; s < kSetCount; ++s) {
      for (int a = 0; a < 3; ++a) f[s][a][k] = ang[s][a] / kArcsecHost;
    }
  }
  for (int si = 0; si < kSetCount; ++si) {
    if (!(t.set_mask & (1u << si))) continue;
    for (int a = 0; a < 3; ++a) {
      AxisCoefficients& c = t.sets[si].axis[a];
      double sum = 0.0;
      for (int k = 0; k < kGrid; ++k) sum += f[si][a][k];
      c.a0_arcsec = toCoefficient(sum / kGrid);
      for (int n = 1; n <= kMaxHarmonics; ++n) {
        double ca = 0.0, sb = 0.0;
        for (int k = 0; k < kGrid; ++k) {
          const double u = 2.0 * kPiHost * k / kGrid;
          ca += f[si][a][k] * std::cos(n * u);
          sb += f[si][a][k] * std::sin(n * u);
        }
        c.a_arcsec[n - 1] = toCoefficient(2.0 * ca / kGrid);
        c.b_arcsec[n - 1] = toCoefficient(2.0 * sb / kGrid);
      }
    }
  }
  return t;
}

}  // namespace lfe::sim

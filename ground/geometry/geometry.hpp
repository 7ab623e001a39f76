// Host geometry shared by the scenario writers: small rotations, the nadir frame, wire times.
#pragma once

#include <string>

#include "common/eigen.hpp"

namespace lfe::sim {

constexpr double kPiHost = 3.14159265358979323846;
constexpr double kDegHost = kPiHost / 180.0;
constexpr double kArcsecHost = kPiHost / 648000.0;

// Rotation by the rotation vector theta [rad] (axis theta/|theta|, angle |theta|).
Quat rotationVector(const Vec3& theta_rad);

// Nadir frame in the frame of r, v: x along track (towards v), z nadir (-r), y = z x x (minus the
// orbit normal). Returns q_frame_from_body.
Quat nadirAttitude(const Vec3& r, const Vec3& v);

// A time tag as the codec carries it (CUC, 2^-24 s), so truth and packets agree exactly.
double wireTime(double t_s);

}  // namespace lfe::sim

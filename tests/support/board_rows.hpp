// Board attitude rows made from a pose (the truth's, in the tests): what a replay CSV would hold if
// the board's attitude were exact. No CppUTest macros here: include before it.
#pragma once

#include <vector>

#include "common/types.hpp"
#include "inversion/board_pose.hpp"

namespace lfe::test {

// The pose's camera attitude q_gcrs_from_cam at t0 + dt.
inline Quat cameraOf(const lfe::sim::PoseFunction& pose, double t0, double dt) {
  const lfe::sim::CameraPose p = pose(t0, dt);
  return (p.q_gcrs_from_body * p.q_body_from_cam).normalized();
}

// Board rows at 10 Hz on [t_begin, t_end] with the pose's camera attitude, all valid.
inline std::vector<lfe::sim::BoardAttitudeRow> boardRows(const lfe::sim::PoseFunction& pose, double t_begin,
                                                         double t_end) {
  std::vector<lfe::sim::BoardAttitudeRow> rows;
  for (int k = 0; t_begin + 0.1 * k <= t_end; ++k) {
    rows.push_back({t_begin + 0.1 * k, cameraOf(pose, t_begin, 0.1 * k), lfe::out_flags::kAttitudeValid});
  }
  return rows;
}

}  // namespace lfe::test

// The camera file lfe-camera-1 (docs/icd/camera-file.md): what the ground knows of the push-broom
// camera from its laboratory and in-flight geometric calibration: the interior orientation
// (detectors, line rate, the direction-angle cubics psi_x(s), psi_y(s) of the detector index) and
// the GPS antenna lever arm. The ground's attitude inversion reads it instead of a simulator
// scenario; lfe-sim generate writes its scenario's camera.model into it.
#pragma once

#include <string>

#include "geometry/camera.hpp"

namespace lfe::sim {

// Throws std::runtime_error naming the file, the line and the field on any error: the format, a
// number, or a limit of checkCameraModel.
CameraModel readCameraFile(const std::string& path);

// Every number as %.17g, so that the file reads back bit for bit. Throws naming the file.
void writeCameraFile(const std::string& path, const CameraModel& model);

}  // namespace lfe::sim

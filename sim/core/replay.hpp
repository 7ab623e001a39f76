// TEMPORARY forwarding header (issue 13, layout): the unit is ground/replay/replay.hpp now.
// sim/bench/ still includes "core/replay.hpp" and is being edited on another branch; this
// file goes once the bench includes "replay/replay.hpp".
#pragma once

#include "replay/replay.hpp"

// TEMPORARY forwarding header (issue 13, layout): the unit is ground/fit/fourier_fit.hpp now.
// sim/bench/ still includes "core/fourier_fit.hpp" and is being edited on another branch; this
// file goes once the bench includes "fit/fourier_fit.hpp".
#pragma once

#include "fit/fourier_fit.hpp"

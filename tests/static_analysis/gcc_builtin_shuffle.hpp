// TEMPORARY, for clang-tidy only (tests/static_analysis.sh, TIDY_TEMP_SHIM): remove once GCC's
// vector extensions have left fsw/ (fourier_lanes.hpp, rotation.hpp, attitude.hpp, compensator.cpp).
//
// clang has no __builtin_shuffle (GCC's; clang's is __builtin_shufflevector with constant
// indices), so clang-14 cannot parse the nine TUs that include fsw/math/rotation.hpp or
// fsw/model/fourier_lanes.hpp. These declarations give the calls their GCC type (the operands'
// vector type) so that clang-tidy can analyse those TUs; their value is NOT the shuffle's: never
// compiled into anything, force-included (-include) into clang-tidy's parse only. Findings on
// the shuffle lines' values would be unreliable (there were none when this was written).
#pragma once

template <class V, class M>
inline V __builtin_shuffle(V a, M /*mask*/) {
  return a;
}
template <class V, class M>
inline V __builtin_shuffle(V a, V /*b*/, M /*mask*/) {
  return a;
}

# Build settings of the on-board code (fsw/ and on-board hal/): the platform part.
# Toolchain files (toolchain/) name compilers and sysroots only; the rules live here.
#
# lfe_flight_options  PRIVATE to lfe_fsw / lfe_hal: the flight rules.
#   -fno-exceptions -fno-rtti   errors are values; no RTTI
#   -ffp-contract=off           no fused multiply-add: bit-identical results on x86-64, ARM, PowerPC
#   -fno-math-errno             sqrt compiles to the IEEE instruction (correctly rounded), no errno call
# lfe_eigen_config    PUBLIC: every translation unit that sees fsw headers must see Eigen
#                     configured the same way (type layout), host tools and tests included.
#   EIGEN_DONT_VECTORIZE        Eigen's SIMD paths reorder sums: no bit-exactness across targets
#   EIGEN_NO_MALLOC             (private to the flight libraries) any Eigen heap use asserts
#   EIGEN_MPL2_ONLY             only MPL2-licensed Eigen code
#   -ffp-contract=off           also here: fsw headers hold inline maths (datum rotation, boresight,
#                               small-angle kernels) that ground tools compile into their own code;
#                               the ground must compute the same datum as the board.
#
# What an integrator's code compiles with (the installed lfe::fsw / lfe::hal and lfe.pc,
# cmake/Package.cmake; in-tree the ALIAS targets lfe::fsw / lfe::hal): lfe_eigen_config's
# settings and EIGEN_NO_MALLOC, since an integrator's code is flight code. The lists below are the
# one place these settings are named.
set(LFE_EIGEN_DEFINITIONS EIGEN_DONT_VECTORIZE EIGEN_MPL2_ONLY)
set(LFE_EIGEN_OPTIONS -ffp-contract=off)
set(LFE_FLIGHT_DEFINITIONS EIGEN_NO_MALLOC)

add_library(lfe_eigen_config INTERFACE)
set_target_properties(lfe_eigen_config PROPERTIES EXPORT_NAME eigen_config)
target_compile_definitions(lfe_eigen_config INTERFACE ${LFE_EIGEN_DEFINITIONS})
target_compile_options(lfe_eigen_config INTERFACE ${LFE_EIGEN_OPTIONS})
target_link_libraries(lfe_eigen_config INTERFACE Eigen3::Eigen)

add_library(lfe_flight_options INTERFACE)
# EIGEN_NO_MALLOC here, not in lfe_eigen_config: host tools may use dynamic Eigen (the ground
# fits); it changes no type layout, so the two may differ.
target_compile_definitions(lfe_flight_options INTERFACE ${LFE_FLIGHT_DEFINITIONS})
target_compile_options(lfe_flight_options INTERFACE
  -fno-exceptions -fno-rtti -ffp-contract=off -fno-math-errno
  -Wall -Wextra -Werror -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion)

# lfe_static_library(name sources...): a static library, or an interface library while a part of
# the tree has no sources yet (so every configure succeeds). Sets LFE_SCOPE in the caller.
macro(lfe_static_library name)
  if("${ARGN}" STREQUAL "")
    add_library(${name} INTERFACE)
    set(LFE_SCOPE INTERFACE)
    set(LFE_PRIVATE INTERFACE)
  else()
    add_library(${name} STATIC ${ARGN})
    set(LFE_SCOPE PUBLIC)
    set(LFE_PRIVATE PRIVATE)
  endif()
endmacro()

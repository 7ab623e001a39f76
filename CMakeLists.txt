cmake_minimum_required(VERSION 3.22)
project(lfe VERSION 0.1.0 LANGUAGES CXX)

# The on-board component (fsw/, hal/) is always built. Host tools and tests need
# host libraries (CLI11, nlohmann-json, CppUTest); cross builds switch them off.
option(LFE_BUILD_HOST "Build the host tools (ground/, sim/) and benchmarks" ON)
option(LFE_BUILD_TESTS "Build the CppUTest runners and checks (needs CppUTest for this target)" ON)
# Platform settings of a cross target (flags, not compilers): toolchain/platform/<name>.cmake.
set(LFE_PLATFORM "" CACHE STRING "Target platform file in toolchain/platform (empty: host)")
# Verification builds (docs/design/verification.md): presets asan, coverage and fuzz set these.
set(LFE_SANITIZE "" CACHE STRING "Sanitizers the build is instrumented with (documentation for tests; flags come from the preset)")
option(LFE_COVERAGE "GCC --coverage build (preset coverage)" OFF)
option(LFE_BUILD_FUZZ "libFuzzer targets (tests/fuzz, clang only; preset fuzz)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Flight-code rules as compile options (the platform part; toolchain files name compilers only).
include(cmake/FlightOptions.cmake)
if(LFE_PLATFORM)
  include(${CMAKE_CURRENT_SOURCE_DIR}/toolchain/platform/${LFE_PLATFORM}.cmake)
endif()

add_subdirectory(fsw)
add_subdirectory(hal)

if(LFE_BUILD_HOST)
  add_subdirectory(ground)  # the ground segment; sim/ builds on it
  add_subdirectory(sim)
endif()
if(LFE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LFE_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

cmake_minimum_required(VERSION 3.22)
project(lfe VERSION 0.2.0
        DESCRIPTION "Star-tracker low-frequency-error compensation: on-board libraries, ground segment, simulator"
        LANGUAGES CXX)

# Built on its own (the top-level project) or as a part of an integrator's build
# (add_subdirectory, FetchContent; docs/integrator-guide.md). As a part it builds only the on-board
# libraries by default and sets nothing of the parent's: no build type, no output folders.
# The on-board component (fsw/, hal/) is always built. Host tools and tests need
# host libraries (CLI11, nlohmann-json, CppUTest); cross builds switch them off.
option(LFE_BUILD_HOST "Build the host tools (ground/, sim/) and benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(LFE_BUILD_TESTS "Build the CppUTest runners and checks (needs CppUTest for this target)" ${PROJECT_IS_TOP_LEVEL})
option(LFE_INSTALL "Install rules and the exported package lfe::fsw, lfe::hal (cmake/Package.cmake)" ${PROJECT_IS_TOP_LEVEL})
# Platform settings of a cross target (flags, not compilers): toolchain/platform/<name>.cmake.
set(LFE_PLATFORM "" CACHE STRING "Target platform file in toolchain/platform (empty: host)")
# Verification builds (docs/design/verification.md): presets asan, coverage and fuzz set these.
set(LFE_SANITIZE "" CACHE STRING "Sanitizers the build is instrumented with (documentation for tests; flags come from the preset)")
option(LFE_COVERAGE "GCC --coverage build (preset coverage)" OFF)
option(LFE_BUILD_FUZZ "libFuzzer targets (tests/fuzz, clang only; preset fuzz)" OFF)

# C++17 unless a parent project chose its standard (the libraries also require cxx_std_17 of
# their users, fsw/CMakeLists.txt). Directory variables: they reach lfe's targets only.
if(NOT DEFINED CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()
# One bin/ and one lib/ of this build: the tools, the tests and the target scripts find them
# there. Set when lfe is the top-level project; as a part, only if lfe's own tests are built and
# the parent chose no folders (its choice is kept; these stay directory variables of lfe's tree).
if(PROJECT_IS_TOP_LEVEL OR (LFE_BUILD_TESTS AND NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY))
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

include(GNUInstallDirs)  # the install layout, also in the libraries' INSTALL_INTERFACE paths
# Flight-code rules as compile options (the platform part; toolchain files name compilers only).
include(${PROJECT_SOURCE_DIR}/cmake/FlightOptions.cmake)
if(LFE_PLATFORM)
  include(${PROJECT_SOURCE_DIR}/toolchain/platform/${LFE_PLATFORM}.cmake)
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
if(LFE_INSTALL)
  include(${PROJECT_SOURCE_DIR}/cmake/Package.cmake)
endif()

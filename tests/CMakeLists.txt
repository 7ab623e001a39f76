# CppUTest runners: one per unit folder (tests/<area>/<unit>/*.cpp -> test_<area>_<unit>).
# CppUTest comes through pkg-config: Debian's CMake package file for it is broken.
# Cross targets: CppUTest built for the target from Debian's source package (tests/targets/run.sh)
# under LFE_CPPUTEST_PREFIX; only the on-board units' runners are built (fsw/*, hal/codec), run
# through CMAKE_CROSSCOMPILING_EMULATOR (qemu).
set(LFE_CPPUTEST_PREFIX "" CACHE PATH "CppUTest built for a cross target (empty: the host's, via pkg-config)")
if(LFE_CPPUTEST_PREFIX)
  add_library(lfe_cpputest INTERFACE)
  target_include_directories(lfe_cpputest INTERFACE ${LFE_CPPUTEST_PREFIX}/include)
  target_link_libraries(lfe_cpputest INTERFACE ${LFE_CPPUTEST_PREFIX}/lib/libCppUTest.a)
  set(LFE_CPPUTEST lfe_cpputest)
  set(LFE_TEST_AREAS fsw hal)
  set(LFE_TEST_HOST_ONLY hal/host)  # file-backed ports: host code
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CPPUTEST REQUIRED IMPORTED_TARGET cpputest)
  set(LFE_CPPUTEST PkgConfig::CPPUTEST)
  set(LFE_TEST_AREAS fsw hal ground sim)
  set(LFE_TEST_HOST_ONLY "")
endif()

set(LFE_SOURCE_DIR ${PROJECT_SOURCE_DIR})
# The ICD pages, for the test that decodes their example dumps (no directory listing on targets).
file(GLOB lfe_icd_pages CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/docs/icd ${PROJECT_SOURCE_DIR}/docs/icd/*.md)
list(SORT lfe_icd_pages)
list(JOIN lfe_icd_pages "," LFE_ICD_PAGES)
set(LFE_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})

function(lfe_add_runner area unit)
  if("${area}/${unit}" IN_LIST LFE_TEST_HOST_ONLY)
    return()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/${unit}/*.cpp)
  # A platform may leave out test files it cannot build (toolchain/platform/*.cmake says why).
  foreach(excluded IN LISTS LFE_TARGET_TEST_EXCLUDE)
    list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/${excluded})
  endforeach()
  if(NOT sources)
    return()
  endif()
  set(target test_${area}_${unit})
  add_executable(${target} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/main.cpp ${LFE_TARGET_STARTUP}
                           ${LFE_TARGET_TEST_SUPPORT})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS ON)  # M_PI in tests on newlib too
  if(LFE_CPPUTEST_PREFIX)
    target_link_libraries(${target} PRIVATE lfe_hal lfe_fsw ${LFE_CPPUTEST})
  else()
    target_link_libraries(${target} PRIVATE lfe_sim_host lfe_sim_core lfe_ground_host lfe_ground_core lfe_hal_host
                                            lfe_hal lfe_fsw ${LFE_CPPUTEST})
  endif()
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(${target} PRIVATE
    LFE_SOURCE_DIR="${LFE_SOURCE_DIR}"
    LFE_TEST_DATA_DIR="${LFE_TEST_DATA_DIR}"
    LFE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    LFE_ICD_PAGES="${LFE_ICD_PAGES}")
  if(CMAKE_CROSSCOMPILING)
    # Under qemu the long accuracy sweeps run a reduced grid (the test says which); the host keeps
    # the full one.
    target_compile_definitions(${target} PRIVATE LFE_TEST_REDUCED_GRID=1)
  endif()
  add_test(NAME ${area}.${unit} COMMAND ${target})
endfunction()

foreach(area IN LISTS LFE_TEST_AREAS)
  file(GLOB units LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${area}
       ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*)
  foreach(unit IN LISTS units)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area}/${unit})
      lfe_add_runner(${area} ${unit})
    endif()
  endforeach()
endforeach()

# Real GRACE-FO products for tests/ground/import (outside the repository; the test says when it
# skips them). Overridden at run time by the environment variable LFE_SHARED_DATA.
set(LFE_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "shared test data (holds gracefo-2023-06-01/); never copied into the repository")
if(TARGET test_ground_import)
  target_compile_definitions(test_ground_import PRIVATE LFE_SHARED_DATA_DIR="${LFE_SHARED_DATA_DIR}")
endif()

# Non-CppUTest checks (heap counting, symbol audit, golden replay) are added below as they exist.
if(NOT LFE_CPPUTEST_PREFIX)
  include(${CMAKE_CURRENT_SOURCE_DIR}/checks.cmake)
endif()

# Fuzz targets' properties over their seed corpora, and the seeds against their generator
# (tests/fuzz; the libFuzzer build itself is preset fuzz).
if(NOT LFE_CPPUTEST_PREFIX)
  add_subdirectory(fuzz)
endif()

# The fault campaign's scorer (tests/sim/faults) links the campaign library.
if(TARGET test_sim_faults)
  target_link_libraries(test_sim_faults PRIVATE lfe_sim_faults)
endif()

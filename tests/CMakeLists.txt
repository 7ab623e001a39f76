# CppUTest runners: one per unit folder (tests/<area>/<unit>/*.cpp -> test_<area>_<unit>).
# CppUTest comes through pkg-config: Debian's CMake package file for it is broken.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPUTEST REQUIRED IMPORTED_TARGET cpputest)

set(LFE_SOURCE_DIR ${PROJECT_SOURCE_DIR})
set(LFE_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})

function(lfe_add_runner area unit)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/${unit}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target test_${area}_${unit})
  add_executable(${target} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/main.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE lfe_sim_core lfe_hal_host lfe_hal lfe_fsw PkgConfig::CPPUTEST)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(${target} PRIVATE
    LFE_SOURCE_DIR="${LFE_SOURCE_DIR}"
    LFE_TEST_DATA_DIR="${LFE_TEST_DATA_DIR}"
    LFE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_test(NAME ${area}.${unit} COMMAND ${target})
endfunction()

foreach(area fsw hal sim)
  file(GLOB units LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${area}
       ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*)
  foreach(unit IN LISTS units)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area}/${unit})
      lfe_add_runner(${area} ${unit})
    endif()
  endforeach()
endforeach()

# Non-CppUTest checks (heap counting, symbol audit, golden replay) are added below as they exist.
include(${CMAKE_CURRENT_SOURCE_DIR}/checks.cmake OPTIONAL)

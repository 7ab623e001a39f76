# lfe_fsw: the on-board compensator core. Heap-free, exception-free, deterministic.
# One folder per unit; each unit's .cpp files are part of the one static library.
set(LFE_FSW_UNITS common math attitude model phase table compensator uplink)
set(LFE_FSW_SOURCES "")
foreach(unit IN LISTS LFE_FSW_UNITS)
  file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${unit}/*.cpp)
  list(APPEND LFE_FSW_SOURCES ${unit_sources})
endforeach()
lfe_static_library(lfe_fsw ${LFE_FSW_SOURCES})
set_target_properties(lfe_fsw PROPERTIES EXPORT_NAME fsw)
# One include directory: "compensator/compensator.hpp" in the tree and in an installed prefix
# (include/lfe/fsw, cmake/Package.cmake).
target_include_directories(lfe_fsw ${LFE_SCOPE} $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lfe/fsw>)
target_compile_features(lfe_fsw ${LFE_SCOPE} cxx_std_17)
target_link_libraries(lfe_fsw ${LFE_SCOPE} lfe_eigen_config)
if(LFE_SCOPE STREQUAL "PUBLIC")
  target_link_libraries(lfe_fsw PRIVATE $<BUILD_INTERFACE:lfe_flight_options>)
endif()

# What an integrator's code compiles with beyond lfe_eigen_config (cmake/FlightOptions.cmake):
# EIGEN_NO_MALLOC, and on a cross target the platform's ABI options (the libraries' float ABI and
# instruction set; toolchain/platform/<name>.cmake). The installed lfe::fsw carries them; in the
# tree lfe::fsw is lfe_fsw_flight, which adds them to lfe_fsw (lfe_fsw itself leaves them to the
# flight code: the host tools use dynamic Eigen).
target_compile_definitions(lfe_fsw INTERFACE "$<INSTALL_INTERFACE:${LFE_FLIGHT_DEFINITIONS}>")
target_compile_options(lfe_fsw INTERFACE "$<INSTALL_INTERFACE:${LFE_PLATFORM_ABI_OPTIONS}>")
target_link_options(lfe_fsw INTERFACE "$<INSTALL_INTERFACE:${LFE_PLATFORM_ABI_OPTIONS}>")
add_library(lfe_fsw_flight INTERFACE)
target_link_libraries(lfe_fsw_flight INTERFACE lfe_fsw)
target_compile_definitions(lfe_fsw_flight INTERFACE ${LFE_FLIGHT_DEFINITIONS})
target_compile_options(lfe_fsw_flight INTERFACE ${LFE_PLATFORM_ABI_OPTIONS})
target_link_options(lfe_fsw_flight INTERFACE ${LFE_PLATFORM_ABI_OPTIONS})
add_library(lfe::fsw ALIAS lfe_fsw_flight)

# A mission's own configuration header (fsw/common/config.hpp): its #include path, e.g.
# -DLFE_MISSION_CONFIG=my_mission_cfg.hpp with its folder in LFE_MISSION_CONFIG_DIR. Carried to
# every user of lfe_fsw, so that the libraries and their users see the same values; installed with
# the headers (include/lfe/mission, cmake/Package.cmake).
set(LFE_MISSION_CONFIG "" CACHE STRING "mission header overriding the LFE_CFG_* values of fsw/common/config.hpp")
set(LFE_MISSION_CONFIG_DIR "" CACHE PATH "folder of LFE_MISSION_CONFIG")
if(LFE_MISSION_CONFIG)
  target_compile_definitions(lfe_fsw ${LFE_SCOPE} "LFE_MISSION_CONFIG=\"${LFE_MISSION_CONFIG}\"")
  if(LFE_MISSION_CONFIG_DIR)
    target_include_directories(lfe_fsw ${LFE_SCOPE} $<BUILD_INTERFACE:${LFE_MISSION_CONFIG_DIR}>
                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lfe/mission>)
  endif()
endif()

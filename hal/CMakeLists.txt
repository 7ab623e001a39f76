# lfe_hal: ports (interfaces), the one CCSDS codec and the cycle runner. On-board code.
file(GLOB LFE_HAL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/codec/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/runner/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/store/*.cpp)
lfe_static_library(lfe_hal ${LFE_HAL_SOURCES})
set_target_properties(lfe_hal PROPERTIES EXPORT_NAME hal)
# "ports.hpp", "runner/cycle_runner.hpp": hal/ in the tree, include/lfe/hal when installed.
target_include_directories(lfe_hal ${LFE_SCOPE} $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lfe/hal>)
target_link_libraries(lfe_hal ${LFE_SCOPE} lfe_fsw)
if(LFE_SCOPE STREQUAL "PUBLIC")
  target_link_libraries(lfe_hal PRIVATE $<BUILD_INTERFACE:lfe_flight_options>)
endif()
# In the tree lfe::hal is lfe_hal with lfe::fsw's integrator settings (fsw/CMakeLists.txt); the
# installed lfe::hal gets them through the installed lfe::fsw.
add_library(lfe_hal_flight INTERFACE)
target_link_libraries(lfe_hal_flight INTERFACE lfe_hal lfe_fsw_flight)
add_library(lfe::hal ALIAS lfe_hal_flight)

# Host adapters (hal/host/): file-backed ports. Host rules (may allocate), not flight code; not
# installed (the package is the on-board part).
if(LFE_BUILD_HOST)
  file(GLOB LFE_HAL_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp)
  lfe_static_library(lfe_hal_host ${LFE_HAL_HOST_SOURCES})
  target_include_directories(lfe_hal_host ${LFE_SCOPE} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lfe_hal_host ${LFE_SCOPE} lfe_hal)
  if(LFE_SCOPE STREQUAL "PUBLIC")
    target_compile_options(lfe_hal_host PRIVATE -Wall -Wextra -Werror)
  endif()
endif()

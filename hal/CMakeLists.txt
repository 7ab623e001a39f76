# lfe_hal: ports (interfaces), the one CCSDS codec and the cycle runner. On-board code.
file(GLOB LFE_HAL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/codec/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/runner/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/store/*.cpp)
lfe_static_library(lfe_hal ${LFE_HAL_SOURCES})
target_include_directories(lfe_hal ${LFE_SCOPE} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lfe_hal ${LFE_SCOPE} lfe_fsw)
if(LFE_SCOPE STREQUAL "PUBLIC")
  target_link_libraries(lfe_hal PRIVATE lfe_flight_options)
endif()

# Host adapters (hal/host/): file-backed ports. Host rules (may allocate), not flight code.
if(LFE_BUILD_HOST)
  file(GLOB LFE_HAL_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp)
  lfe_static_library(lfe_hal_host ${LFE_HAL_HOST_SOURCES})
  target_include_directories(lfe_hal_host ${LFE_SCOPE} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lfe_hal_host ${LFE_SCOPE} lfe_hal)
  if(LFE_SCOPE STREQUAL "PUBLIC")
    target_compile_options(lfe_hal_host PRIVATE -Wall -Wextra -Werror)
  endif()
endif()

# Command-line front end. The commands live in a library so tests can run them in-process;
# the executables are thin.
set(REGRASP_CLI_SOURCES
  cli/cli.cpp
  cli/cmd_info.cpp
)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/cgcp.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/connect.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/manip.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/bench.cmake)

add_library(regrasp_cli STATIC ${REGRASP_CLI_SOURCES})
target_include_directories(regrasp_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(regrasp_cli PUBLIC regrasp_core)
if(REGRASP_CLI_LIBRARIES)
  target_link_libraries(regrasp_cli PRIVATE ${REGRASP_CLI_LIBRARIES})
endif()

add_executable(regrasp regrasp/main.cpp)
target_link_libraries(regrasp PRIVATE regrasp_cli)

if(REGRASP_BUILD_GUI)
  add_executable(regrasp-studio studio/main.cpp)
  target_link_libraries(regrasp-studio PRIVATE regrasp_gui)
endif()

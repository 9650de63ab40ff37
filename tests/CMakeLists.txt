find_package(GTest REQUIRED)
include(GoogleTest)

# Test data: bundled scenes and the real robot models next to the project (may be absent).
set(REGRASP_SOURCE_DIR ${PROJECT_SOURCE_DIR})
get_filename_component(REGRASP_SHARED_ROBOTS ${PROJECT_SOURCE_DIR}/../shared/robots ABSOLUTE)

function(regrasp_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE regrasp_cli GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # test_support.h
  target_compile_definitions(${name} PRIVATE
    REGRASP_SOURCE_DIR="${REGRASP_SOURCE_DIR}"
    TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    REGRASP_SHARED_ROBOTS="${REGRASP_SHARED_ROBOTS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

regrasp_test(test_foundation
  test_math.cpp
  test_robot_model.cpp
  test_kinematics.cpp
  test_analytic_ik.cpp
  test_scene.cpp
  test_collision.cpp
  test_certificates.cpp
  test_cli_info.cpp
)
include(${CMAKE_CURRENT_SOURCE_DIR}/cgcp.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/connect.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/manip.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenes.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/reliability.cmake)
if(REGRASP_BUILD_GUI)
  include(${CMAKE_CURRENT_SOURCE_DIR}/gui.cmake)
endif()
if(REGRASP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

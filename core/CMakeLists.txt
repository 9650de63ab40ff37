# libregrasp_core: the planner library. No Qt, no OpenSceneGraph.
# Each area lists its own sources in a file of its own (explicit lists, no globbing).
set(REGRASP_CORE_SOURCES
  src/math.cpp
  src/geometry.cpp
  src/robot_model.cpp
  src/kinematics.cpp
  src/analytic_ik.cpp
  src/domains.cpp
  src/scene.cpp
  src/collision.cpp
  src/stop.cpp
  src/parameters.cpp
  src/motion.cpp
)
include(${CMAKE_CURRENT_SOURCE_DIR}/cgcp/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/connect/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/manip/sources.cmake)

# Convex hulls of robot meshes (robot.convex_hulls): Debian's libqhull-dev.
find_library(QHULL_R_LIBRARY qhull_r REQUIRED)
add_library(regrasp_core STATIC ${REGRASP_CORE_SOURCES})
target_include_directories(regrasp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(regrasp_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE fcl assimp::assimp yaml-cpp tinyxml2::tinyxml2 PkgConfig::URDFDOM ${QHULL_R_LIBRARY})

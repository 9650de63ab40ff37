# libregrasp_gui: the studio's widgets and the OpenSceneGraph viewer (Qt5 + OSG, no osgQt).
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets OpenGL Charts Svg)
find_package(OpenSceneGraph REQUIRED osgViewer osgGA osgDB osgUtil osgText)
find_package(OpenGL REQUIRED)

set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

set(REGRASP_GUI_SOURCES
  include/regrasp/gui/colors.h
  include/regrasp/gui/event_log.h
  include/regrasp/gui/main_window.h
  include/regrasp/gui/osg_shapes.h
  include/regrasp/gui/parameter_panel.h
  include/regrasp/gui/path_playback.h
  include/regrasp/gui/path_player.h
  include/regrasp/gui/planner_backend.h
  include/regrasp/gui/planning_session.h
  include/regrasp/gui/roadmap_history.h
  include/regrasp/gui/roadmap_node.h
  include/regrasp/gui/robot_node.h
  include/regrasp/gui/scene_tree.h
  include/regrasp/gui/scene_view.h
  include/regrasp/gui/settings.h
  include/regrasp/gui/stats_panel.h
  include/regrasp/gui/studio.h
  include/regrasp/gui/viewer_widget.h
  src/colors.cpp
  src/event_log.cpp
  src/main_window.cpp
  src/osg_shapes.cpp
  src/parameter_panel.cpp
  src/path_playback.cpp
  src/path_player.cpp
  src/planner_backend.cpp
  src/planning_session.cpp
  src/roadmap_history.cpp
  src/roadmap_node.cpp
  src/robot_node.cpp
  src/scene_tree.cpp
  src/scene_view.cpp
  src/settings.cpp
  src/stats_panel.cpp
  src/studio.cpp
  src/viewer_widget.cpp
  ${PROJECT_SOURCE_DIR}/resources/studio.qrc
)

add_library(regrasp_gui STATIC ${REGRASP_GUI_SOURCES})
target_include_directories(regrasp_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(regrasp_gui SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(regrasp_gui
  PUBLIC regrasp_core Qt5::Widgets Qt5::OpenGL Qt5::Charts ${OPENSCENEGRAPH_LIBRARIES}
         OpenGL::GL
  PRIVATE Qt5::Svg)

# Tests of the gui area: QtTest executables. Widget-only tests run on Qt's offscreen platform;
# tests that need OpenGL carry the CTest label `gl` and run under xvfb-run (Mesa's llvmpipe).
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
find_program(XVFB_RUN xvfb-run)

function(regrasp_gui_test name needs_gl)
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE regrasp_gui regrasp_cli Qt5::Test)
  target_compile_definitions(${name} PRIVATE
    REGRASP_SOURCE_DIR="${REGRASP_SOURCE_DIR}"
    TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/gui/data")
  # Private settings and runtime directories: tests never touch the user's studio settings.
  set(env "XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/${name}-config"
          "XDG_RUNTIME_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}-runtime")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${name}-runtime)
  file(CHMOD ${CMAKE_CURRENT_BINARY_DIR}/${name}-runtime PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
  if(needs_gl)
    if(NOT XVFB_RUN)
      message(WARNING "xvfb-run not found: ${name} (OpenGL) will fail without a display")
      add_test(NAME ${name} COMMAND ${name})
    else()
      add_test(NAME ${name} COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:${name}>)
    endif()
    set_tests_properties(${name} PROPERTIES LABELS "gl;gui" TIMEOUT 1800 ENVIRONMENT "${env}")
  else()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "gui" TIMEOUT 300
                         ENVIRONMENT "${env};QT_QPA_PLATFORM=offscreen")
  endif()
endfunction()

regrasp_gui_test(test_gui_logic OFF gui/test_gui_logic.cpp)
regrasp_gui_test(test_studio ON gui/test_studio.cpp)
target_compile_definitions(test_studio PRIVATE REGRASP_STUDIO_EXE="$<TARGET_FILE:regrasp-studio>")
add_dependencies(test_studio regrasp-studio)

# CLI commands of the connect area: list(APPEND REGRASP_CLI_SOURCES cli/...)
list(APPEND REGRASP_CLI_SOURCES cli/cmd_bench_connect.cpp)
# OMPL is a benchmark-only dependency: bench-connect compares against its RRTConnect. The core
# library never needs it.
if(REGRASP_WITH_OMPL)
  find_package(ompl QUIET)
  if(ompl_FOUND OR OMPL_FOUND)
    # Only OMPL's own include directory: its list also names /usr/include, which as -I would
    # break the compiler's #include_next chain.
    set_source_files_properties(cli/cmd_bench_connect.cpp PROPERTIES
      COMPILE_DEFINITIONS REGRASP_HAVE_OMPL=1
      INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIR}")
    # libompl itself: it names its Boost runtime libraries, whose -dev links Debian may lack.
    find_library(REGRASP_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} NO_DEFAULT_PATH)
    list(APPEND REGRASP_CLI_LIBRARIES ${REGRASP_OMPL_LIBRARY})
    message(STATUS "bench-connect: comparing against OMPL ${OMPL_VERSION}")
  else()
    message(STATUS "bench-connect: OMPL not found, its comparison is left out")
  endif()
endif()

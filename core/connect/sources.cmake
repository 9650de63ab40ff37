# Sources of the connect area (paths relative to core/).
list(APPEND REGRASP_CORE_SOURCES)

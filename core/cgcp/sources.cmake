# Sources of the cgcp area (paths relative to core/): CG∩CP exploration, paper §4.2 and §5.1.
list(APPEND REGRASP_CORE_SOURCES
  cgcp/closed_chain.cpp
  cgcp/reach.cpp
  cgcp/sampler.cpp
  cgcp/type1.cpp
  cgcp/visibility_prm.cpp
)

# Tests of the cgcp area (use regrasp_test(name files...)): CG∩CP exploration, paper §4.2, §5.1.
regrasp_test(test_cgcp
  cgcp/test_sampler.cpp
  cgcp/test_type1.cpp
  cgcp/test_visibility_prm.cpp
  cgcp/test_cli_explore.cpp
)

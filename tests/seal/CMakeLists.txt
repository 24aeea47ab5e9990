r2i2_test(test_seal_cohesive LABEL verification SOURCES test_seal_cohesive.c)
r2i2_test(test_seal_kinetics LABEL verification SOURCES test_seal_kinetics.c)
r2i2_test(test_seal_cycles LABEL verification SOURCES test_seal_cycles.c)
r2i2_test(test_seal_width LABEL verification SOURCES test_seal_width.c)
r2i2_test(test_seal_width_fused LABEL verification SOURCES test_seal_width_fused.c)
r2i2_test(test_seal_fin LABEL verification SOURCES test_seal_fin.c)
r2i2_script_test(test_seal_case LABEL regression TIMEOUT 250
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_seal_case.py)
r2i2_script_test(test_seal_width_case LABEL regression TIMEOUT 250
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_seal_width_case.py)

# Case-reader tests: keys read from case.yaml, their defaults, echoes and the messages of
# bad input (file, line, key, value, what was expected; exit status 65).
if(R2I2_SYSTEM_PYTHON)
  r2i2_script_test(test_case_probes LABEL cli COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_case_probes.py)
  r2i2_script_test(test_case_refine LABEL cli COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_case_refine.py)
endif()
r2i2_test(test_case_material_ids LABEL unit SOURCES test_material_ids.c)

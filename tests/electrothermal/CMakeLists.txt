# Electrothermal tests: each writes small case directories to /tmp, meshes them and
# checks the model against analytic values (DESIGN.md section 6) or conservation laws.
r2i2_test(test_et_resistance LABEL verification SOURCES test_et_resistance.c)
r2i2_test(test_et_lumped LABEL verification SOURCES test_et_lumped.c)
r2i2_test(test_et_fin LABEL verification SOURCES test_et_fin.c)
r2i2_test(test_et_strip LABEL verification SOURCES test_et_strip.c)
r2i2_test(test_et_energy LABEL verification SOURCES test_et_energy.c)
r2i2_test(test_et_layered LABEL verification SOURCES test_et_layered.c)
r2i2_test(test_et_natural LABEL verification SOURCES test_et_natural.c)
r2i2_test(test_et_sigma LABEL verification SOURCES test_et_sigma.c)
if(R2I2_SYSTEM_PYTHON)
  r2i2_script_test(test_et_case LABEL regression COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_et_case.py)
  r2i2_script_test(test_et_probes LABEL verification COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_et_probes.py)
endif()

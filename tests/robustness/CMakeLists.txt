# Robustness (docs/robustness.md): interruption by SIGINT/SIGTERM, the limits section,
# and guards tripped by cases built to trip them.
r2i2_test(test_limits LABEL robustness SOURCES test_limits.c)
r2i2_script_test(test_interrupt LABEL robustness TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_interrupt.py)
# valgrind cannot run sanitized binaries: memcheck only in plain builds
find_program(R2I2_VALGRIND valgrind)
if(R2I2_VALGRIND AND NOT R2I2_SANITIZE AND NOT R2I2_FUZZ)
  r2i2_script_test(test_memcheck LABEL memcheck TIMEOUT 240
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_memcheck.sh ${R2I2_VALGRIND})
endif()
r2i2_script_test(test_limits_cli LABEL robustness TIMEOUT 120
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_limits_cli.py)
r2i2_test(test_guards LABEL robustness SOURCES test_guards.c)
r2i2_script_test(test_restart LABEL robustness TIMEOUT 600
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_restart.py)
r2i2_script_test(test_budgets LABEL robustness TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_budgets.py)
r2i2_test(test_mem_restart LABEL robustness SOURCES test_mem_restart.c)
r2i2_script_test(test_mesh_child LABEL robustness TIMEOUT 120
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_mesh_child.py)
r2i2_script_test(test_restart_stages LABEL robustness TIMEOUT 600
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_restart_stages.py)

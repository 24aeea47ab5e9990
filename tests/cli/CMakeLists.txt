# The command line as a user meets it: every class of bad input gets the documented
# exit status and a message naming file, line, key and value; a good case runs.
r2i2_script_test(test_cli_bad_input LABEL cli TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input.py)
r2i2_script_test(test_cli_run LABEL cli TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_run.py)
r2i2_script_test(test_cli_svg_case LABEL cli TIMEOUT 120
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_svg_case.py)
r2i2_script_test(test_cli_sweep LABEL cli TIMEOUT 200
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.py)
r2i2_script_test(test_cli_study_cooldown LABEL cli TIMEOUT 250
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_study_cooldown.py)
r2i2_script_test(test_cli_sweep_resume LABEL cli TIMEOUT 200
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_resume.py)
r2i2_script_test(test_cli_study_seal_width LABEL cli TIMEOUT 250
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_study_seal_width.py)
r2i2_script_test(test_cli_study_accuracy LABEL cli TIMEOUT 250
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_study_accuracy.py)
# --compare: the sheet and layered fidelities on one mesh ladder, against one reference
r2i2_script_test(test_cli_study_accuracy_compare LABEL cli TIMEOUT 120
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_study_accuracy_compare.py)
# Two MPI ranks against the serial run. Needs an MPI build and mpirun; not under ASan:
# OpenMPI's own allocations (opal, pmix, hwloc) are reported as leaks at exit and ASan's
# shadow memory makes its shared-memory transport unreliable, so the sanitizer tree
# skips it rather than suppressing a library's internals wholesale.
find_program(R2I2_MPIRUN NAMES mpirun)
if(R2I2_MPI AND MPI_C_FOUND AND R2I2_MPIRUN AND NOT R2I2_SANITIZE)
  r2i2_script_test(test_cli_sweep_mpi LABEL cli TIMEOUT 250
    COMMAND ${CMAKE_COMMAND} -E env R2I2_MPIRUN=${R2I2_MPIRUN}
            ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_mpi.py)
endif()
r2i2_script_test(test_cli_progress LABEL cli TIMEOUT 120
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_progress.py)
# docs/tutorial.md as a tested document: its commands run, its quoted lines compared
# (15 s; not in the sanitizer tree, where it takes 110 s and adds no code path the other
# cli tests do not run there)
if(NOT R2I2_SANITIZE)
  r2i2_script_test(test_cli_tutorial LABEL cli TIMEOUT 400
    COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_tutorial.py)
endif()

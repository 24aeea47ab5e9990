# Basin-hopping on analytic functions, the laser-cutter SVG round trip, and
# `r2i2 inverse` on a tiny case and on bad input.
r2i2_test(test_opt_basinhop LABEL verification SOURCES test_basinhop.c)
r2i2_test(test_opt_inverse_svg LABEL unit SOURCES test_inverse_svg.c)
r2i2_script_test(test_cli_inverse LABEL cli TIMEOUT 400
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_inverse.py)
r2i2_test(test_opt_surface LABEL verification SOURCES test_surface.c)
r2i2_script_test(test_cli_inverse_surface LABEL cli TIMEOUT 400
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_inverse_surface.py)
r2i2_script_test(test_cli_inverse_joint LABEL cli TIMEOUT 400
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_inverse_joint.py)

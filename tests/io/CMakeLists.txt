# io tests: one program per behaviour.
r2i2_test(test_io_tree LABEL unit SOURCES test_tree.c)

# results folder, summary.json, CSV, field output (helper "io")
r2i2_test(test_io_results LABEL unit SOURCES test_results.c)
r2i2_test(test_io_summary LABEL unit SOURCES test_summary.c)
r2i2_test(test_io_csv LABEL unit SOURCES test_csv.c)
# test_io_fields writes fields_test.h5/.xdmf; meshio and h5dump then read that pair.
r2i2_test(test_io_fields LABEL unit SOURCES test_fields.c)
set_tests_properties(test_io_fields PROPERTIES FIXTURES_SETUP io_fields_pair)
r2i2_script_test(test_io_fields_meshio LABEL unit
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_xdmf_meshio.py fields_test.xdmf)
set_tests_properties(test_io_fields_meshio PROPERTIES FIXTURES_REQUIRED io_fields_pair)
find_program(H5DUMP h5dump)
if(H5DUMP)
  r2i2_script_test(test_io_fields_h5dump LABEL unit COMMAND ${H5DUMP} fields_test.h5)
else()
  message(WARNING "h5dump not found (Debian package hdf5-tools): test_io_fields_h5dump will fail")
  r2i2_script_test(test_io_fields_h5dump LABEL unit COMMAND ${CMAKE_COMMAND} -E false)
endif()
set_tests_properties(test_io_fields_h5dump PROPERTIES FIXTURES_REQUIRED io_fields_pair)

# Mesh tests: each builds the shared fixture layout (mesh_fixture.h) and meshes it once
# or twice (about a second each).
r2i2_test(test_mesh_regions LABEL verification SOURCES test_mesh_regions.c)
r2i2_test(test_mesh_electrodes LABEL unit SOURCES test_mesh_electrodes.c)
r2i2_test(test_mesh_quality LABEL unit SOURCES test_mesh_quality.c)
r2i2_test(test_mesh_errors LABEL unit SOURCES test_mesh_errors.c)
r2i2_test(test_mesh_locate LABEL unit SOURCES test_mesh_locate.c)
r2i2_test(test_mesh_refine LABEL unit SOURCES test_mesh_refine.c)
# An arc-built SVG whose electrodes start on the heater's arc vertices (issue 20, item 2)
r2i2_script_test(test_mesh_svg_arc LABEL unit TIMEOUT 120
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_mesh_svg_arc.py)

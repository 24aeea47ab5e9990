# Mesh tests: each builds the shared fixture layout (mesh_fixture.h) and meshes it once
# or twice (about a second each).
r2i2_test(test_mesh_regions LABEL verification SOURCES test_mesh_regions.c)
r2i2_test(test_mesh_electrodes LABEL unit SOURCES test_mesh_electrodes.c)
r2i2_test(test_mesh_quality LABEL unit SOURCES test_mesh_quality.c)
r2i2_test(test_mesh_errors LABEL unit SOURCES test_mesh_errors.c)
r2i2_test(test_mesh_locate LABEL unit SOURCES test_mesh_locate.c)

r2i2_test(test_geom_shapes LABEL unit SOURCES test_shapes.c)
r2i2_test(test_geom_areas LABEL verification SOURCES test_areas.c)
r2i2_test(test_geom_ops LABEL unit SOURCES test_ops.c)
r2i2_test(test_geom_layout LABEL unit SOURCES test_layout.c)
r2i2_test(test_geom_svg LABEL unit SOURCES test_svg.c)
target_compile_definitions(test_geom_svg PRIVATE
  GEOM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

r2i2_test(test_core_error LABEL unit SOURCES test_error.c)
r2i2_test(test_core_units LABEL unit SOURCES test_units.c)
r2i2_test(test_core_pool LABEL unit SOURCES test_pool.c)

r2i2_test(test_seal_cohesive LABEL verification SOURCES test_seal_cohesive.c)
r2i2_test(test_seal_kinetics LABEL verification SOURCES test_seal_kinetics.c)
r2i2_test(test_seal_cycles LABEL verification SOURCES test_seal_cycles.c)
r2i2_test(test_seal_width LABEL verification SOURCES test_seal_width.c)

r2i2_test(test_scene_plan LABEL unit SOURCES test_plan.c)
r2i2_test(test_scene_store LABEL unit SOURCES test_store.c)

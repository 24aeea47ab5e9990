r2i2_test(test_scene_plan LABEL unit SOURCES test_plan.c)
r2i2_test(test_scene_store LABEL unit SOURCES test_store.c)
# The planner skips physics a scene does not call for; --all-physics measures the time saved.
r2i2_script_test(test_scene_plan_time_saved LABEL regression TIMEOUT 200
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plan_time_saved.py)
# repeat: a list of stages N times (cases/cycle-50 cut to 3 cycles)
r2i2_script_test(test_scene_repeat_cycles LABEL regression TIMEOUT 200
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_repeat_cycles.py)
# a released seal re-forms at the next vacuum stage (the default chain twice)
r2i2_script_test(test_scene_reform_cycle LABEL regression TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_reform_cycle.py)
# the coupled release: cohesive seal reheated while inflated, the membrane decides (cases/release-strip)
r2i2_script_test(test_scene_coupled_release LABEL regression TIMEOUT 200
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_coupled_release.py)
# the mesh cache of sweeps and studies: one meshing per layout, the same bits, damaged files missed
r2i2_script_test(test_scene_mesh_cache LABEL regression TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_mesh_cache.py)
# transition times and the timeline figure on the default chain, coarse (cases/bend-diamond-28x28)
r2i2_script_test(test_scene_transitions LABEL regression TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_transitions.py)

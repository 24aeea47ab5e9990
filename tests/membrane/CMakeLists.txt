# Membrane solver tests: seconds each in a release build; the heavier ones get a longer
# timeout for sanitizer builds (-O0 with ASan is about 10 times slower).
r2i2_test(test_membrane_kernels LABEL unit SOURCES test_kernels.c)
r2i2_test(test_membrane_hessian LABEL unit SOURCES test_hessian.c)
r2i2_test(test_membrane_newton LABEL verification SOURCES test_newton.c TIMEOUT 300)
r2i2_test(test_membrane_measures LABEL unit SOURCES test_measures.c)
r2i2_test(test_membrane_fill LABEL verification SOURCES test_fill.c)
r2i2_test(test_membrane_measures_axis LABEL unit SOURCES test_measures_axis.c)
r2i2_test(test_membrane_threads LABEL unit SOURCES test_threads.c)
r2i2_test(test_membrane_lanes LABEL unit SOURCES test_lanes.c)
r2i2_test(test_membrane_hencky LABEL verification SOURCES test_hencky.c TIMEOUT 300)
r2i2_test(test_membrane_laminate LABEL verification SOURCES test_laminate.c TIMEOUT 300)
r2i2_test(test_membrane_continuation LABEL verification SOURCES test_continuation.c TIMEOUT 300)
r2i2_test(test_membrane_balloon LABEL verification SOURCES test_balloon.c TIMEOUT 300)
r2i2_test(test_membrane_tube LABEL verification SOURCES test_tube.c TIMEOUT 300)
r2i2_test(test_membrane_energy LABEL verification SOURCES test_energy.c TIMEOUT 300)
r2i2_test(test_membrane_stability LABEL stability SOURCES test_stability.c TIMEOUT 300)
# the very fine mesh (18 432 elements): 15 s CPU in a release build, 123 s under ASan at -O1,
# so not in sanitizer builds (its memory paths are those of the smaller stability meshes)
if(NOT R2I2_SANITIZE)
  r2i2_test(test_membrane_fine_mesh LABEL stability SOURCES test_fine_mesh.c TIMEOUT 600)
endif()
r2i2_script_test(test_membrane_scene_pillow LABEL regression TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_pillow.py)
r2i2_script_test(test_membrane_scene_quasistatic LABEL regression TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_quasistatic.py)
r2i2_test(test_membrane_curvature LABEL verification SOURCES test_curvature.c)
r2i2_test(test_membrane_chambers LABEL verification SOURCES test_chambers.c TIMEOUT 600)
# the 3x3 grid: three configurations (about 20 s CPU); one under the sanitizers
set(R2I2_GRID_STAGES "")
if(R2I2_SANITIZE)
  set(R2I2_GRID_STAGES seal-x)
endif()
# the grid on the quasi-static solver (about 11 s), and the state carried across a change of
# seal pattern, explicit and quasi-static (about 15 s); not under the sanitizers: their
# Newton load steps would take minutes there
if(NOT R2I2_SANITIZE)
  r2i2_script_test(test_membrane_supply LABEL verification TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_supply.py)
r2i2_script_test(test_membrane_carried_state LABEL regression TIMEOUT 300
    COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_carried_state.py)
  r2i2_script_test(test_membrane_grid_quasistatic LABEL stability TIMEOUT 300
    COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_grid_quasistatic.py)
endif()
r2i2_script_test(test_membrane_grid_stability LABEL stability TIMEOUT 600
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_grid_stability.py ${R2I2_GRID_STAGES})
r2i2_script_test(test_membrane_scene_chambers LABEL regression TIMEOUT 300
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_chambers.py)
# cohesive seals: (b) cold seal = fused shape, (d) sudden step and (r) restart, (a) peel opening and energy
# (about 40 s CPU; not in sanitizer builds, where it would take several minutes)
r2i2_test(test_membrane_cohesive_shape LABEL verification SOURCES test_cohesive.c ARGS b TIMEOUT 600)
r2i2_test(test_membrane_cohesive_stability LABEL stability SOURCES test_cohesive.c ARGS dr TIMEOUT 600)
if(NOT R2I2_SANITIZE)
  r2i2_test(test_membrane_cohesive_peel LABEL verification SOURCES test_cohesive.c ARGS a TIMEOUT 300)
endif()
# mirror-image seals on the mirrored mesh: the opposite twist (two inflations, about 10 s CPU;
# over 300 s under the sanitizers, so there both stop after 1500 steps, still mirror images)
if(R2I2_SANITIZE)
  r2i2_test(test_membrane_twist_mirror LABEL verification SOURCES test_twist_mirror.c ARGS --steps 1500
    TIMEOUT 300)
else()
  r2i2_test(test_membrane_twist_mirror LABEL verification SOURCES test_twist_mirror.c TIMEOUT 300)
endif()
# the converged 28x28 bend angle against the finest mesh run (about 55 s on two threads in a
# release build; not in sanitizer builds, where it would take over 10 minutes)
if(NOT R2I2_SANITIZE)
  r2i2_script_test(test_membrane_converged_bend LABEL regression TIMEOUT 900
    COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_converged_bend.py)
  set_tests_properties(test_membrane_converged_bend PROPERTIES PROCESSORS 2)
  # the same mesh on the quasi-static solver (about 2-3 min on one core)
  r2i2_script_test(test_membrane_converged_quasistatic LABEL regression TIMEOUT 1200
    COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_converged_quasistatic.py)
endif()
# the inflated shape's figure on the converged 28x28 case's coarse mesh (three runs of a few
# seconds each)
r2i2_script_test(test_membrane_shape_figure LABEL regression TIMEOUT 600
  COMMAND ${R2I2_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_shape_figure.py)

# Every test sees the source tree and the r2i2 binary. Under ASan, fontconfig's
# process-lifetime caches (reached through cairo's text) are reported as leaks; they are
# fontconfig's, freed only by FcFini, so tests/lsan.supp names them. Tests run two at a
# time on two cores, and the explicit solver's OpenMP team (the cases' threads: 2) spins
# at its barriers while another test holds a core: 29 802 steps of the default chain took
# 270 s beside three other jobs against 20 s alone. Passive waiting gives the core back.
set(R2I2_TEST_ENV "R2I2_SOURCE_DIR=${PROJECT_SOURCE_DIR};R2I2_BINARY=$<TARGET_FILE:r2i2>"
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp" "OMP_WAIT_POLICY=PASSIVE")

# One small program per behaviour, labelled unit / verification / stability /
# regression / cli. r2i2_test(NAME LABEL <label> SOURCES <files...> [ARGS ...])
function(r2i2_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;ARGS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE r2i2lib)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABEL}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "${R2I2_TEST_ENV}")
endfunction()

# Scripted tests of the command line (shell or Debian's python3, never the pyenv one).
find_program(R2I2_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
function(r2i2_script_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "COMMAND" ${ARGN})
  add_test(NAME ${name} COMMAND ${T_COMMAND} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABEL}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "${R2I2_TEST_ENV}")
endfunction()

file(GLOB R2I2_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${R2I2_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Fuzz harnesses for the hostile-input readers (docs/robustness.md):
#   fuzz_case   case.yaml (+ an optional material card) through r2i2_case_load
#   fuzz_svg    SVG text through r2i2_svg_parse and r2i2_svg_region
#   fuzz_units  one value through r2i2_unit_parse and r2i2_quantity_parse
# Normal builds (any compiler): each harness links with replay.c into a program that
# runs its seed corpus once, so every build (and the ASan+UBSan one) replays it.
# -DR2I2_FUZZ=ON (clang): each harness is also a libFuzzer fuzzer, and ctest runs it
# for R2I2_FUZZ_SECONDS from the seeds (new inputs go to the build folder, not the tree).
set(R2I2_FUZZ_TARGETS case svg units)
set(R2I2_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzzer runs under ctest -L fuzz")

foreach(t ${R2I2_FUZZ_TARGETS})
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  r2i2_test(test_fuzz_replay_${t} LABEL fuzz TIMEOUT 120
    SOURCES fuzz_${t}.c replay.c ARGS ${seeds})
  if(R2I2_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.c)
    target_link_libraries(fuzz_${t} PRIVATE r2i2lib)
    target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${t})
    file(MAKE_DIRECTORY ${work} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
    r2i2_script_test(test_fuzz_run_${t} LABEL fuzz TIMEOUT 300
      COMMAND $<TARGET_FILE:fuzz_${t}> -max_total_time=${R2I2_FUZZ_SECONDS} -timeout=10
              -rss_limit_mb=2048 -print_final_stats=1
              -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${t}-
              ${work} ${seeds})
  endif()
endforeach()

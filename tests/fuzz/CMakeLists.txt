# Fuzz targets (libFuzzer). See tests/fuzz/README.md.
#
# With HAPTICD_FUZZ=ON (clang): each target is a libFuzzer executable, built by `fuzz_all` and run by
# ctest (label `fuzz`) for a short bounded time on its seed corpus tests/fuzz/corpus/<name>/.
# Otherwise (the normal gcc build): each target is linked with replay_main.cpp instead and runs once
# over its seed corpus as an ordinary test (label `fuzz-replay`), so the corpus stays exercised and the
# target keeps compiling warning-free.
set(HAPTICD_FUZZ_SECONDS 20 CACHE STRING "Seconds per fuzz target in the ctest fuzz runs")
if(HAPTICD_FUZZ)
  add_custom_target(fuzz_all)
endif()

# hapticd_fuzz(NAME SOURCES a.cpp LIBS lib1 [DICT file.dict])
function(hapticd_fuzz name)
  cmake_parse_arguments(F "" "DICT" "SOURCES;LIBS" ${ARGN})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(HAPTICD_FUZZ)
    add_executable(${name} ${F_SOURCES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all ${name})
    # New inputs go to the build tree (first directory); the repository's seed corpus is read-only.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
    file(MAKE_DIRECTORY ${work}/corpus ${work}/artifacts)
    set(args -max_total_time=${HAPTICD_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10 -max_len=8192
             -print_final_stats=1 -artifact_prefix=${work}/artifacts/)
    if(F_DICT)
      list(APPEND args -dict=${CMAKE_CURRENT_SOURCE_DIR}/${F_DICT})
    endif()
    add_test(NAME ${name} COMMAND ${name} ${args} ${work}/corpus ${corpus})
    set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600)
  else()
    add_executable(${name}_replay ${F_SOURCES} replay_main.cpp)
    add_test(NAME ${name}_replay COMMAND ${name}_replay ${corpus})
    set_tests_properties(${name}_replay PROPERTIES LABELS fuzz-replay ENVIRONMENT "${HAPTICD_SANITIZER_ENV}")
    set(name ${name}_replay)
  endif()
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  hapticd_warnings(${name})
endfunction()

hapticd_fuzz(scene_fuzz SOURCES scene_fuzz.cpp LIBS hapticd_scene DICT scene.dict)
hapticd_fuzz(mesh_fuzz SOURCES mesh_fuzz.cpp LIBS hapticd_scene)
hapticd_fuzz(glove_frame_fuzz SOURCES glove_frame_fuzz.cpp LIBS hapticd_glove_protocol)
hapticd_fuzz(glove_log_fuzz SOURCES glove_log_fuzz.cpp LIBS hapticd_glove_replay)
# The reader's and the validator's own sources, not their libraries (fusion's filters, DDS): the fuzz
# build compiles only what the target reaches.
hapticd_fuzz(imu_log_fuzz SOURCES imu_log_fuzz.cpp ${PROJECT_SOURCE_DIR}/engine/fusion/imu_log.cpp
             LIBS hapticd_core ZLIB::ZLIB)
hapticd_fuzz(command_fuzz SOURCES command_fuzz.cpp ${PROJECT_SOURCE_DIR}/engine/publish/command.cpp LIBS hapticd_core)

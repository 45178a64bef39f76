# The hapticd binary as a user runs it: exit codes, messages, run summaries, recordings, signals, plots,
# check, compare, bench render (CLI tests of `fuse` are in tests/fusion, of the glove drivers in tests/drivers).
hapticd_test(app_cli_test SOURCES cli_test.cpp check_cli_test.cpp compare_cli_test.cpp bench_render_cli_test.cpp
             truth_cli_test.cpp batch_cli_test.cpp
             LIBS hapticd_loop hapticd_record hapticd_core nlohmann_json::nlohmann_json LABELS app integration CLI)
hapticd_test(app_faults_cli_test SOURCES faults_cli_test.cpp LIBS hapticd_record hapticd_glove_replay hapticd_core
             LABELS app integration CLI)
# Hostile input (issue 15): files that are not files, 50 MB scenes (peak RSS), numbers, --record paths.
hapticd_test(app_hostile_input_test SOURCES hostile_input_cli_test.cpp LABELS app integration CLI)
hapticd_test(bench_mesh_cli_test CLI SOURCES bench_mesh_cli_test.cpp LIBS nlohmann_json::nlohmann_json LABELS app CLI)
hapticd_test(bench_tick_cli_test CLI SOURCES bench_tick_cli_test.cpp LIBS hapticd_loop nlohmann_json::nlohmann_json LABELS app CLI)
# the run's own report (summary lines, manifest.json) from fake drivers: no binary needed
hapticd_test(app_run_report_test SOURCES run_report_test.cpp ${CMAKE_SOURCE_DIR}/engine/app/run_summary.cpp
             LIBS hapticd_loop hapticd_record nlohmann_json::nlohmann_json LABELS app)
# GCC 12's <regex> (std::function inside _StateT) warns maybe-uninitialized at -O1 with the sanitizers, a
# false positive in libstdc++ (GCC bug 105562); the test's own code is not affected.
set_source_files_properties(truth_cli_test.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")

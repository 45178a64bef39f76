hapticd_test(glove_replay_test SOURCES replay_test.cpp LIBS hapticd_glove_replay hapticd_test_alloc LABELS glove replay tsan)
hapticd_test(glove_replay_run_test SOURCES replay_run_test.cpp
  LIBS hapticd_glove_replay hapticd_pty_glove LABELS glove replay integration tsan CLI)
target_compile_definitions(glove_replay_run_test PRIVATE HAPTICD_SOURCE_PATH="${PROJECT_SOURCE_DIR}")

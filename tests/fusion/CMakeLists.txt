hapticd_test(fusion_filter_test SOURCES filter_test.cpp robust_test.cpp LIBS hapticd_fusion hapticd_test_alloc LABELS fusion)
target_compile_definitions(fusion_filter_test PRIVATE HAPTICD_SHARED_DIR="${HAPTICD_SHARED_DIR}")
hapticd_test(fusion_io_test SOURCES imu_log_test.cpp calibration_test.cpp LIBS hapticd_fusion LABELS fusion)
hapticd_test(fusion_cli_test SOURCES fuse_cli_test.cpp LIBS hapticd_core nlohmann_json::nlohmann_json
             LABELS fusion integration)
add_dependencies(fusion_cli_test hapticd)
target_compile_definitions(fusion_cli_test PRIVATE HAPTICD_EXE_PATH="$<TARGET_FILE:hapticd>")
hapticd_test(fusion_loop_test SOURCES loop_stage_test.cpp LIBS hapticd_loop hapticd_fusion hapticd_test_alloc LABELS fusion loop)
hapticd_test(fusion_registry_test SOURCES registry_test.cpp LIBS hapticd_fusion hapticd_scene LABELS fusion)

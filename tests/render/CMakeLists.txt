hapticd_test(render_test SOURCES render_test.cpp LIBS hapticd_render LABELS render)
hapticd_test(render_alloc_test SOURCES render_alloc_test.cpp LIBS hapticd_render hapticd_test_alloc LABELS render)
hapticd_test(bench_render_cli_test SOURCES bench_render_cli_test.cpp LIBS nlohmann_json::nlohmann_json LABELS render)
hapticd_test(compare_cli_test SOURCES compare_cli_test.cpp LIBS hapticd_record LABELS render)

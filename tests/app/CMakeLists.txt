# Drives the hapticd binary (HAPTICD_EXE); it must be built first.
hapticd_test(app_cli_test SOURCES cli_test.cpp LIBS hapticd_record nlohmann_json::nlohmann_json LABELS app integration)
add_dependencies(app_cli_test hapticd)

hapticd_test(record_test SOURCES record_test.cpp compare_test.cpp LIBS hapticd_record hapticd_test_alloc nlohmann_json::nlohmann_json LABELS record tsan)

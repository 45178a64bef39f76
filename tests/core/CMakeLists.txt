hapticd_test(core_test SOURCES error_test.cpp input_file_test.cpp log_test.cpp math_test.cpp LIBS hapticd_core spdlog::spdlog LABELS core)
hapticd_test(alloc_counter_test SOURCES alloc_counter_test.cpp LIBS hapticd_core hapticd_test_alloc LABELS core)
hapticd_test(spsc_ring_test SOURCES spsc_ring_test.cpp LIBS hapticd_core hapticd_test_alloc LABELS core tsan)
hapticd_test(serial_spec_test SOURCES serial_spec_test.cpp LIBS hapticd_core LABELS core drivers)

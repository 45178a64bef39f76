hapticd_test(core_test SOURCES error_test.cpp math_test.cpp LIBS hapticd_core LABELS core)

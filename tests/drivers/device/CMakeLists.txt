hapticd_test(device_sim_test SOURCES sim_device_test.cpp LIBS hapticd_device_drivers hapticd_test_alloc LABELS device drivers)
hapticd_test(device_serial_test SOURCES protocol_test.cpp serial_device_test.cpp
             LIBS hapticd_device_serial hapticd_test_alloc LABELS device drivers serial tsan)

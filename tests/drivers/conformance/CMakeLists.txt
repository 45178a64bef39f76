# The driver contracts (engine/core/glove_driver.h, device_driver.h), one typed suite per family run
# against every implementation.
hapticd_test(glove_conformance_test SOURCES glove_conformance_test.cpp
             LIBS hapticd_glove_sim hapticd_glove_serial hapticd_glove_replay hapticd_pty_glove hapticd_test_alloc
             LABELS drivers glove conformance tsan)
hapticd_test(device_conformance_test SOURCES device_conformance_test.cpp
             LIBS hapticd_device_sim hapticd_device_serial hapticd_test_alloc LABELS drivers device conformance tsan)

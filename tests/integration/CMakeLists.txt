# Integration: the hapticd binary driven as a user would.
# DDS: the server against external Python clients (PyPI cyclonedds in the test venv), on loopback.
add_test(NAME integration.dds_run
         COMMAND ${HAPTICD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/dds_run_test.py $<TARGET_FILE:hapticd> ${PROJECT_SOURCE_DIR})
set_tests_properties(integration.dds_run PROPERTIES LABELS "integration;dds" TIMEOUT 300 RESOURCE_LOCK dds)
# rerun: hapticd_client.py view --save against the real server, the .rrd read back with rerun's own reader
add_test(NAME integration.rerun_view
         COMMAND ${HAPTICD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/rerun_view_test.py $<TARGET_FILE:hapticd> ${PROJECT_SOURCE_DIR})
set_tests_properties(integration.rerun_view PROPERTIES LABELS "integration;dds" TIMEOUT 300 RESOURCE_LOCK dds)

hapticd_test(record_test SOURCES record_test.cpp compare_test.cpp hand_geometry_test.cpp LIBS hapticd_record hapticd_test_alloc nlohmann_json::nlohmann_json LABELS record tsan)
# `hapticd export --mcap` read back with PyPI mcap + mcap-ros2-support (the test venv, cmake/python-venv.sh)
add_test(NAME record.mcap_roundtrip
         COMMAND ${HAPTICD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mcap_roundtrip_test.py $<TARGET_FILE:hapticd> ${PROJECT_SOURCE_DIR})
set_tests_properties(record.mcap_roundtrip PROPERTIES LABELS "record;integration" TIMEOUT 300)

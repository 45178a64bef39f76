hapticd_test(publish_test SOURCES command_test.cpp LIBS hapticd_publish LABELS publish)
# DDS on loopback with the external Python client (PyPI cyclonedds in the test venv)
hapticd_test(publish_dds_test SOURCES dds_client_test.cpp LIBS hapticd_publish LABELS publish dds tsan LOCK dds)
target_compile_definitions(publish_dds_test PRIVATE HAPTICD_PYTHON="${HAPTICD_PYTHON}")
# the C++ client in the test speaks DDS itself: the generated types (their code is in hapticd_publish) and Cyclone
target_include_directories(publish_dds_test PRIVATE $<TARGET_PROPERTY:hapticd_idl,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(publish_dds_test PRIVATE CycloneDDS::ddsc)

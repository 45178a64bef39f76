# The firmware's hardware-free code (fw_core) and the shared wire code as the AVR builds it (table-free
# CRC), compiled for the host and checked against the shared test vectors and the host parser.
add_library(hapticd_glove_fw_host STATIC
  ${PROJECT_SOURCE_DIR}/drivers/glove/firmware/fw_core.cpp
  ${PROJECT_SOURCE_DIR}/drivers/glove/serial/glove_wire.c
  ${PROJECT_SOURCE_DIR}/drivers/glove/serial/protocol.cpp)
target_compile_definitions(hapticd_glove_fw_host PRIVATE GW_CRC_NO_TABLE=1)
target_link_libraries(hapticd_glove_fw_host PUBLIC hapticd_core)
hapticd_warnings(hapticd_glove_fw_host)
hapticd_test(glove_firmware_test SOURCES firmware_test.cpp LIBS hapticd_glove_fw_host LABELS glove firmware)

if(TARGET glove_firmware)
  add_test(NAME glove_firmware_fits_atmega328p
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware_size.sh ${HAPTICD_GLOVE_FIRMWARE_ELF} ${AVR_SIZE})
  set_tests_properties(glove_firmware_fits_atmega328p PROPERTIES LABELS "glove;firmware")
endif()

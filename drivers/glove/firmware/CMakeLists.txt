# Glove firmware for the ATmega328P, built with Debian's gcc-avr/avr-libc through a separate toolchain
# invocation (the host build stays host). Target glove_firmware → glove_firmware.hex in this build dir.
find_program(AVR_GCC avr-gcc)
find_program(AVR_GXX avr-g++)
find_program(AVR_OBJCOPY avr-objcopy)
find_program(AVR_SIZE avr-size)
set(HAPTICD_GLOVE_BAUD 500000 CACHE STRING "Glove firmware UART baud rate (bits/s)")

if(AVR_GCC AND AVR_GXX AND AVR_OBJCOPY AND AVR_SIZE)
  set(fw_dir ${CMAKE_CURRENT_BINARY_DIR})
  set(fw_flags -mmcu=atmega328p -DF_CPU=16000000UL -DGLOVE_BAUD=${HAPTICD_GLOVE_BAUD}UL -Os
               -ffunction-sections -fdata-sections -Wall -Wextra -Werror -I${PROJECT_SOURCE_DIR})
  set(fw_cxx_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/hw.cpp
                     ${CMAKE_CURRENT_SOURCE_DIR}/fw_core.cpp)
  set(fw_wire ${PROJECT_SOURCE_DIR}/drivers/glove/serial/glove_wire.c)
  add_custom_command(
    OUTPUT ${fw_dir}/glove_firmware.hex ${fw_dir}/glove_firmware.elf
    COMMAND ${AVR_GCC} ${fw_flags} -std=c99 -c ${fw_wire} -o ${fw_dir}/glove_wire.o
    COMMAND ${AVR_GXX} ${fw_flags} -std=gnu++14 -fno-exceptions -fno-rtti -fno-threadsafe-statics
            ${fw_cxx_sources} ${fw_dir}/glove_wire.o -Wl,--gc-sections -o ${fw_dir}/glove_firmware.elf
    COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom ${fw_dir}/glove_firmware.elf ${fw_dir}/glove_firmware.hex
    COMMAND ${AVR_SIZE} ${fw_dir}/glove_firmware.elf
    DEPENDS ${fw_cxx_sources} ${fw_wire} ${CMAKE_CURRENT_SOURCE_DIR}/fw_core.h ${CMAKE_CURRENT_SOURCE_DIR}/hw.h
            ${PROJECT_SOURCE_DIR}/drivers/glove/serial/glove_wire.h
    COMMENT "Glove firmware (avr-g++, ATmega328P)"
    VERBATIM)
  add_custom_target(glove_firmware ALL DEPENDS ${fw_dir}/glove_firmware.hex)
  set(HAPTICD_GLOVE_FIRMWARE_ELF ${fw_dir}/glove_firmware.elf CACHE INTERNAL "")
else()
  message(STATUS "avr-gcc not found: the glove firmware is not built (cmake/install-deps.sh installs gcc-avr)")
endif()

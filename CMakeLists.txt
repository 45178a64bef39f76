cmake_minimum_required(VERSION 3.25)
# C is required: idlc (Cyclone DDS) generates C sources.
project(hapticd VERSION 0.1.0 DESCRIPTION "Real-time haptic rendering server for wearable haptics" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HAPTICD_WERROR "Treat warnings as errors (on in CI)" OFF)
option(HAPTICD_FUZZ "Build libFuzzer targets (needs clang: CC=clang CXX=clang++)" OFF)
option(HAPTICD_BENCH "Build benchmarks" ON)
set(HAPTICD_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Shared data (data/broad) beside the clone")
set(HAPTICD_PYTHON "python3" CACHE FILEPATH "Python with cyclonedds, vqf and imufusion (cmake/python-venv.sh)")

if(HAPTICD_FUZZ)
  # libFuzzer (tests/fuzz/README.md): every library is built with coverage instrumentation and
  # ASan+UBSan; only the fuzz executables link libFuzzer's main (-fsanitize=fuzzer, tests/fuzz).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HAPTICD_FUZZ needs clang: configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Sanitizers)  # HAPTICD_SANITIZE=address,undefined|thread
include(Warnings)
include(Dependencies)
include(Testing)

# git revision for run manifests
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE HAPTICD_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HAPTICD_GIT_REVISION)
  set(HAPTICD_GIT_REVISION "unknown")
endif()

enable_testing()
add_subdirectory(engine)
add_subdirectory(drivers)
add_subdirectory(tests)

# HAPTICD_SANITIZE: build every target with sanitizers (README "Tests", cmake/run-tests.sh).
#   address,undefined  ASan+UBSan: the whole suite (CI: build-asan)
#   thread             TSan: the tests labelled `tsan` (target tsan_all; CI: build-tsan)
# gcc only: its runtimes are shared libraries, so tests/support/alloc_counter's operator new (linked into
# the test executables) takes precedence over the runtime's; clang 14's static runtimes define operator
# new too and the link fails with "multiple definition". Every report is fatal (-fno-sanitize-recover=all)
# and the run-time options below are set on every GoogleTest test (hapticd_test, cmake/Testing.cmake) and
# fuzz replay; the few plain add_test() runs of the hapticd binary get the runtimes' defaults (leaks are
# detected, the first report is fatal).
set(HAPTICD_SANITIZE "" CACHE STRING "Sanitizers: address,undefined (ASan+UBSan) or thread (TSan); empty for none")
if(HAPTICD_SANITIZE STREQUAL "ON")  # the former boolean option meant ASan+UBSan
  set(HAPTICD_SANITIZE "address,undefined" CACHE STRING "" FORCE)
elseif(HAPTICD_SANITIZE STREQUAL "OFF")
  set(HAPTICD_SANITIZE "" CACHE STRING "" FORCE)
endif()

set(HAPTICD_SANITIZER_ENV "")
if(HAPTICD_SANITIZE)
  if(NOT HAPTICD_SANITIZE MATCHES "^(address,undefined|undefined,address|address|undefined|thread)$")
    message(FATAL_ERROR "HAPTICD_SANITIZE='${HAPTICD_SANITIZE}': use address,undefined or thread")
  endif()
  if(HAPTICD_FUZZ)
    message(FATAL_ERROR "HAPTICD_SANITIZE and HAPTICD_FUZZ are separate builds (the fuzz build has ASan+UBSan)")
  endif()
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "HAPTICD_SANITIZE needs gcc: its shared sanitizer runtimes let alloc_counter replace "
                        "operator new")
  endif()
  # -O1 -g1 (line tables: traces keep file:line) after the build type's flags: a third less compile time
  # than RelWithDebInfo's -O2 -g under ASan+UBSan (Eigen-heavy sources), and still fast enough to run.
  add_compile_options(-O1 -g1 -fsanitize=${HAPTICD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${HAPTICD_SANITIZE})
  set(_supp ${CMAKE_CURRENT_LIST_DIR}/sanitizers)
  # Leaks are errors (LeakSanitizer, at exit of every test process); lsan.supp lists the system
  # libraries' own (none of ours). UBSan: a stack trace for every report.
  list(APPEND HAPTICD_SANITIZER_ENV
       "ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_init_order=1:halt_on_error=1"
       "LSAN_OPTIONS=suppressions=${_supp}/lsan.supp:print_suppressions=0"
       "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  if(HAPTICD_SANITIZE STREQUAL "thread")
    # tsan.supp: races inside Cyclone DDS (a system library, not instrumented; see the file).
    list(APPEND HAPTICD_SANITIZER_ENV
         "TSAN_OPTIONS=suppressions=${_supp}/tsan.supp:second_deadlock_stack=1:print_suppressions=0")
  endif()
endif()

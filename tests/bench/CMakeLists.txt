# Benchmarks (Google Benchmark): one folder per module; not run by ctest (except short smoke runs).
if(NOT HAPTICD_BENCH)
  return()
endif()
foreach(dir device fusion glove hand)
  add_subdirectory(${dir})
endforeach()

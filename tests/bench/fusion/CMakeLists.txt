# Fusion benchmarks (not ctest tests): accuracy on BROAD beside VQF/Fusion, and speed per update.
add_executable(fusion_accuracy accuracy.cpp)
target_link_libraries(fusion_accuracy PRIVATE hapticd_fusion)
target_compile_definitions(fusion_accuracy PRIVATE
  HAPTICD_BROAD_DIR="${HAPTICD_SHARED_DIR}/data/broad"
  HAPTICD_PYTHON_EXE="${HAPTICD_PYTHON}"
  HAPTICD_PEERS_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/peers.py")
hapticd_warnings(fusion_accuracy)

# VQF's C++ reference (MIT) compiled from the PyPI wheel found in ${HAPTICD_PYTHON}'s environment, if
# present: the speed ratio needs it in the same binary. Its code is not part of this repository.
execute_process(COMMAND ${HAPTICD_PYTHON} -c "import vqf, os; print(os.path.join(os.path.dirname(vqf.__file__), 'cpp'))"
                OUTPUT_VARIABLE _vqf_cpp OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _vqf_rc)
add_executable(fusion_speed speed.cpp)
target_link_libraries(fusion_speed PRIVATE hapticd_fusion benchmark::benchmark)
hapticd_warnings(fusion_speed)
if(_vqf_rc EQUAL 0 AND EXISTS "${_vqf_cpp}/vqf.cpp")
  message(STATUS "fusion_speed: VQF C++ reference from ${_vqf_cpp}")
  add_library(hapticd_vqf_reference STATIC "${_vqf_cpp}/vqf.cpp")
  target_include_directories(hapticd_vqf_reference SYSTEM PUBLIC "${_vqf_cpp}")
  target_link_libraries(fusion_speed PRIVATE hapticd_vqf_reference)
  target_compile_definitions(fusion_speed PRIVATE HAPTICD_HAVE_VQF)
else()
  message(STATUS "fusion_speed: VQF sources not found via ${HAPTICD_PYTHON}; speed ratio to VQF unavailable")
endif()

# One command for every figure: accuracy table (with VQF/Fusion) then speed.
add_custom_target(fusion_figures
  COMMAND $<TARGET_FILE:fusion_accuracy>
  COMMAND $<TARGET_FILE:fusion_speed> --benchmark_min_time=0.5
  DEPENDS fusion_accuracy fusion_speed USES_TERMINAL)

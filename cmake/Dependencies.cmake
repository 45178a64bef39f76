# Every third-party dependency, found once. Installed by cmake/install-deps.sh (Debian 12 packages).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp 0.7 REQUIRED)          # target: yaml-cpp (0.7 has no namespaced target)
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
# Bullet in double precision only: never mix with the float build (btScalar changes size).
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)
find_package(CycloneDDS 0.10 REQUIRED)
find_package(GTest 1.12 REQUIRED)
find_package(benchmark 1.7 REQUIRED)

# OpenCV: only core/imgproc/imgcodecs are installed (not the heavy libopencv-dev with its CMake
# package), so an imported target is built by hand.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
set(_hapticd_cv_libs)
foreach(_m core imgproc imgcodecs)
  find_library(OPENCV_${_m}_LIBRARY opencv_${_m} REQUIRED)
  list(APPEND _hapticd_cv_libs ${OPENCV_${_m}_LIBRARY})
endforeach()
add_library(hapticd_opencv INTERFACE)
target_include_directories(hapticd_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
target_link_libraries(hapticd_opencv INTERFACE ${_hapticd_cv_libs})
add_library(hapticd::opencv ALIAS hapticd_opencv)

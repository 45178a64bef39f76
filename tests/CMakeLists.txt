# Tests mirror engine/ and drivers/; plus integration, fuzz and bench.
add_subdirectory(support)
foreach(dir core fusion hand contact render device scene loop calibrate publish record app
            drivers integration fuzz bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# One library per module; each module's CMakeLists.txt declares hapticd_<module>.
# Order matters only where a module links another.
foreach(module core fusion hand contact render device scene loop calibrate bench publish record app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

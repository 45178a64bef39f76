# One library per module; each module's CMakeLists.txt declares hapticd_<module>.
# Order matters only where a module links another.
foreach(module core fusion hand contact render device scene loop calibrate bench publish record app)
  add_subdirectory(${module})
endforeach()

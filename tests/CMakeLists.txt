# Tests mirror engine/ and drivers/; plus integration, fuzz and bench.
add_subdirectory(support)
foreach(dir core fusion hand contact render device scene loop calibrate publish record app
            drivers integration fuzz bench)
  add_subdirectory(${dir})
endforeach()

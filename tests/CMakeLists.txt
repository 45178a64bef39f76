# Tests mirror engine/ and drivers/; plus integration, fuzz and bench.
add_subdirectory(support)
foreach(dir core fusion hand contact render device scene loop publish record app
            drivers/glove drivers/device integration fuzz bench)
  add_subdirectory(${dir})
endforeach()

# Scene files: YAML → validated SceneSpec. The only module that includes yaml-cpp.
add_library(hapticd_scene spec.cpp parse.cpp yaml_reader.cpp mesh.cpp summary.cpp)
target_link_libraries(hapticd_scene PUBLIC hapticd_core PRIVATE hapticd_fusion yaml-cpp)
hapticd_warnings(hapticd_scene)

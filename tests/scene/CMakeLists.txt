hapticd_test(scene_test SOURCES parse_test.cpp errors_test.cpp mesh_test.cpp
             readme_schema_test.cpp driver_options_test.cpp
             LIBS hapticd_scene hapticd_driver_catalog hapticd_glove_sim LABELS scene)
hapticd_test(scene_check_cli_test SOURCES check_cli_test.cpp LIBS hapticd_core LABELS scene cli)
add_dependencies(scene_check_cli_test hapticd)

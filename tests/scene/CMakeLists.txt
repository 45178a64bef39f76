hapticd_test(scene_test SOURCES parse_test.cpp errors_test.cpp mesh_test.cpp limits_test.cpp
             readme_schema_test.cpp driver_options_test.cpp
             LIBS hapticd_scene hapticd_driver_catalog hapticd_glove_sim LABELS scene)

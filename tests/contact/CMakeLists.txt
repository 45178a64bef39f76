hapticd_test(contact_query_test SOURCES contact_query_test.cpp LIBS hapticd_contact LABELS contact)
hapticd_test(contact_alloc_test SOURCES contact_alloc_test.cpp LIBS hapticd_contact hapticd_test_alloc LABELS contact)
hapticd_test(internal_edges_test SOURCES internal_edges_test.cpp
             LIBS hapticd_contact hapticd_scene hapticd_bench PkgConfig::BULLET64 LABELS contact)
hapticd_test(contact_spawn_test SOURCES spawn_test.cpp LIBS hapticd_contact hapticd_test_alloc LABELS contact)

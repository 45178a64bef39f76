hapticd_test(render_test SOURCES render_test.cpp LIBS hapticd_render LABELS render)
hapticd_test(render_alloc_test SOURCES render_alloc_test.cpp LIBS hapticd_render hapticd_test_alloc LABELS render)
hapticd_test(contact_events_test SOURCES contact_events_test.cpp LIBS hapticd_render LABELS render)

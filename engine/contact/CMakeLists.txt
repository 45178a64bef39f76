add_library(hapticd_contact contact_world.cpp internal_edges.cpp)
target_link_libraries(hapticd_contact PUBLIC hapticd_core PRIVATE PkgConfig::BULLET64 Threads::Threads)
hapticd_warnings(hapticd_contact)

# Driver tests: one folder per driver family, the layering check, the conformance suite.
add_subdirectory(layering)
add_subdirectory(glove)
add_subdirectory(device)
add_subdirectory(rig)
add_subdirectory(conformance)

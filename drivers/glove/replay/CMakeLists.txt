# hapticd_glove_replay: the raw glove log (glove.raw), recording a run's glove stream, replay, CSV export.
add_library(hapticd_glove_replay glove_log.cpp recording_glove.cpp replay_glove.cpp)
target_link_libraries(hapticd_glove_replay PUBLIC hapticd_glove_protocol Threads::Threads)
hapticd_warnings(hapticd_glove_replay)

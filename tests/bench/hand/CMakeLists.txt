# The hand stage per tick: joints + forward kinematics, and with the fusion of 12 sensors in front.
add_executable(hand_bench hand_bench.cpp)
target_link_libraries(hand_bench PRIVATE hapticd_hand hapticd_fusion benchmark::benchmark)
hapticd_warnings(hand_bench)

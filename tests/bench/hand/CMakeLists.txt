# The hand stage per tick: joints + forward kinematics, and with the fusion of 12 sensors in front.
add_executable(hand_bench hand_bench.cpp)
target_link_libraries(hand_bench PRIVATE hapticd_hand benchmark::benchmark)
if(TARGET hapticd_fusion)
  target_link_libraries(hand_bench PRIVATE hapticd_fusion)
  target_compile_definitions(hand_bench PRIVATE HAPTICD_HAVE_FUSION=1)
endif()
hapticd_warnings(hand_bench)

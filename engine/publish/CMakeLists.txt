# engine/publish: state out over DDS, commands in. The only module that includes Cyclone DDS.
set(_idl ${CMAKE_CURRENT_SOURCE_DIR}/idl)
idlc_generate(TARGET hapticd_idl BASE_DIR ${_idl} INCLUDES ${_idl}
  FILES ${_idl}/hapticd/HandState.idl
        ${_idl}/builtin_interfaces/msg/Time.idl ${_idl}/std_msgs/msg/Header.idl
        ${_idl}/sensor_msgs/msg/JointState.idl ${_idl}/geometry_msgs/msg/Geometry.idl
        ${_idl}/tf2_msgs/msg/TFMessage.idl)

add_library(hapticd_publish command.cpp publisher.cpp dds_sink.cpp)
target_link_libraries(hapticd_publish PUBLIC hapticd_core hapticd_loop hapticd_scene Threads::Threads PRIVATE hapticd_idl CycloneDDS::ddsc)
hapticd_warnings(hapticd_publish)

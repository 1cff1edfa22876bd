# The `aidrive` command: the one place that links every block library.
add_executable(aidrive main.cpp)
target_compile_options(aidrive PRIVATE ${AIDRIVE_WARNINGS})
target_link_libraries(aidrive PRIVATE aidrive_engine aidrive_analysis aidrive_generic aidrive_ai aidrive_plant
                      CLI11::CLI11 fmt::fmt)
if(TARGET aidrive_ros)
  target_link_libraries(aidrive PRIVATE aidrive_ros)
  target_compile_definitions(aidrive PRIVATE AIDRIVE_WITH_ROS=1)
endif()

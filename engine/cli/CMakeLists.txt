# The `aidrive` command: the one place that links every block library.
add_executable(aidrive main.cpp)
target_compile_options(aidrive PRIVATE ${AIDRIVE_WARNINGS})
target_link_libraries(aidrive PRIVATE aidrive_engine aidrive_analysis aidrive_generic aidrive_ai aidrive_plant
                      CLI11::CLI11 fmt::fmt)
if(TARGET aidrive_fit)
  target_link_libraries(aidrive PRIVATE aidrive_fit)
  target_compile_definitions(aidrive PRIVATE AIDRIVE_WITH_FIT=1)
endif()
if(TARGET aidrive_tune)
  target_link_libraries(aidrive PRIVATE aidrive_tune)  # `aidrive tune` (AIDRIVE_WITH_TUNE)
endif()
if(TARGET aidrive_ros)
  target_link_libraries(aidrive PRIVATE aidrive_ros)
  target_compile_definitions(aidrive PRIVATE AIDRIVE_WITH_ROS=1)
endif()
if(TARGET aidrive_ros2)
  target_link_libraries(aidrive PRIVATE aidrive_ros2)
  target_compile_definitions(aidrive PRIVATE AIDRIVE_WITH_ROS2=1)
endif()

# Plugins (engine/plugin.hpp) are shared libraries left with undefined references to the
# engine and the stock blocks: the CLI exports its symbols to them (-rdynamic) and links
# every aidrive library whole, so that each engine and block function a plugin may call is
# in the executable even when the CLI itself does not use it.
set_target_properties(aidrive PROPERTIES ENABLE_EXPORTS ON)
target_link_options(aidrive PRIVATE
  "LINKER:--whole-archive"
  $<TARGET_FILE:aidrive_engine> $<TARGET_FILE:aidrive_expr> $<TARGET_FILE:aidrive_generic> $<TARGET_FILE:aidrive_ai>
  $<TARGET_FILE:aidrive_plant> $<TARGET_FILE:aidrive_analysis>
  "LINKER:--no-whole-archive")

# The simulated Jackal: motors, drivetrain, chassis and contact, sensors, MCU.
file(GLOB AIDRIVE_PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(aidrive_plant ${AIDRIVE_PLANT_SOURCES})
target_compile_options(aidrive_plant PRIVATE ${AIDRIVE_WARNINGS})
aidrive_precompile(aidrive_plant)
target_link_libraries(aidrive_plant PUBLIC aidrive_engine aidrive_generic)
# sim_node.cpp, the robot nodes' main: their command line, the plant entry as it ran.
target_link_libraries(aidrive_plant PRIVATE yaml-cpp CLI11::CLI11)

if(AIDRIVE_WITH_ROS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ros/CMakeLists.txt)
  add_subdirectory(ros)
endif()
if(AIDRIVE_WITH_ROS2 AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ros2/CMakeLists.txt)
  add_subdirectory(ros2)
endif()

# The Jackal ROS 1 I/O block (jackal_ros), the ROS-served simulator (jackal_sim_node)
# and the latency benchmark. Built with roscpp from Debian 12 (no catkin): roscpp's
# CMake package config gives headers and libraries, and python3-gencpp's gen_cpp.py
# turns msg/Drive.msg into jackal_msgs/Drive.h. Without ROS, nothing here is built.
find_package(roscpp QUIET)
find_package(sensor_msgs QUIET)
# librosbag_storage (reads and writes bags), by path: its CMake package config pulls in
# pluginlib, which Debian 12 ships in ROS 2's layout (ament; /usr/include/<pkg>/<pkg>/),
# and fails the configure. rosbag/bag.h includes pluginlib's headers: their folders
# and the libraries they call are found here too.
find_path(AIDRIVE_ROSBAG_INCLUDE rosbag/bag.h)
find_library(AIDRIVE_ROSBAG_STORAGE rosbag_storage)
set(AIDRIVE_ROSBAG_INCLUDES ${AIDRIVE_ROSBAG_INCLUDE})
set(AIDRIVE_ROSBAG_LIBRARIES ${AIDRIVE_ROSBAG_STORAGE})
foreach(dep pluginlib/class_loader.hpp class_loader/class_loader.hpp
            rcpputils/shared_library.hpp rcutils/types.h ament_index_cpp/get_package_prefix.hpp)
  get_filename_component(dep_name ${dep} DIRECTORY)
  find_path(AIDRIVE_${dep_name}_INCLUDE ${dep} PATH_SUFFIXES ${dep_name})
  if(NOT AIDRIVE_${dep_name}_INCLUDE)
    set(AIDRIVE_ROSBAG_INCLUDE AIDRIVE_ROSBAG_INCLUDE-NOTFOUND)
  endif()
  list(APPEND AIDRIVE_ROSBAG_INCLUDES ${AIDRIVE_${dep_name}_INCLUDE})
endforeach()
foreach(lib console_bridge class_loader)
  find_library(AIDRIVE_${lib}_LIBRARY ${lib})
  if(NOT AIDRIVE_${lib}_LIBRARY)
    set(AIDRIVE_ROSBAG_STORAGE AIDRIVE_ROSBAG_STORAGE-NOTFOUND)
  endif()
  list(APPEND AIDRIVE_ROSBAG_LIBRARIES ${AIDRIVE_${lib}_LIBRARY})
endforeach()
find_package(std_msgs QUIET)
find_program(AIDRIVE_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
find_path(AIDRIVE_GENCPP_TEMPLATES msg.h.template PATHS /usr/share/gencpp NO_DEFAULT_PATH)
# The generator needs the Python that has Debian's genmsg (not a pyenv or venv one).
find_program(AIDRIVE_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(aidrive_genmsg_ok FALSE)
if(AIDRIVE_ROS_PYTHON)
  execute_process(COMMAND ${AIDRIVE_ROS_PYTHON} -c "import genmsg, gencpp"
                  RESULT_VARIABLE aidrive_genmsg_rc OUTPUT_QUIET ERROR_QUIET)
  if(aidrive_genmsg_rc EQUAL 0)
    set(aidrive_genmsg_ok TRUE)
  endif()
endif()

set(aidrive_ros_missing)
if(NOT roscpp_FOUND)
  list(APPEND aidrive_ros_missing "roscpp (ros-core-dev)")
endif()
if(NOT sensor_msgs_FOUND)
  list(APPEND aidrive_ros_missing "sensor_msgs (libsensor-msgs-dev)")
endif()
if(NOT AIDRIVE_ROSBAG_INCLUDE OR NOT AIDRIVE_ROSBAG_STORAGE)
  list(APPEND aidrive_ros_missing "rosbag_storage (librosbag-storage-dev, with its pluginlib-dev, libclass-loader-dev)")
endif()
if(NOT std_msgs_FOUND)
  list(APPEND aidrive_ros_missing "std_msgs (libstd-msgs-dev)")
endif()
if(NOT AIDRIVE_GENCPP OR NOT AIDRIVE_GENCPP_TEMPLATES)
  list(APPEND aidrive_ros_missing "gen_cpp.py (python3-gencpp)")
endif()
if(NOT aidrive_genmsg_ok)
  list(APPEND aidrive_ros_missing "genmsg for /usr/bin/python3 (python3-genmsg)")
endif()
if(aidrive_ros_missing)
  list(JOIN aidrive_ros_missing ", " aidrive_ros_missing)
  if(AIDRIVE_REQUIRE_ALL)
    message(FATAL_ERROR "aidrive: ROS 1 not found (missing: ${aidrive_ros_missing}) but "
                        "AIDRIVE_REQUIRE_ALL=ON: install them with scripts/install-deps.sh, or "
                        "configure with -DAIDRIVE_REQUIRE_ALL=OFF to build without the ROS parts.")
  endif()
  message(STATUS "aidrive: ROS 1 not found (missing: ${aidrive_ros_missing}): the jackal_ros "
                 "block, jackal_sim_node and test_ros are NOT built; install the Debian packages "
                 "with scripts/install-deps.sh to build them.")
  return()
endif()
message(STATUS "aidrive: ROS 1 found: building jackal_ros, jackal_sim_node, bench_ros_latency")

# --- jackal_msgs/Drive.h, generated from the message text the robot uses -----------
set(AIDRIVE_MSG_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/msg_gen)
set(AIDRIVE_DRIVE_H ${AIDRIVE_MSG_INCLUDE}/jackal_msgs/Drive.h)
add_custom_command(
  OUTPUT ${AIDRIVE_DRIVE_H}
  COMMAND ${AIDRIVE_ROS_PYTHON} ${AIDRIVE_GENCPP} ${CMAKE_CURRENT_SOURCE_DIR}/msg/Drive.msg
          -Ijackal_msgs:${CMAKE_CURRENT_SOURCE_DIR}/msg -p jackal_msgs
          -o ${AIDRIVE_MSG_INCLUDE}/jackal_msgs -e ${AIDRIVE_GENCPP_TEMPLATES}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msg/Drive.msg ${AIDRIVE_GENCPP}
          ${AIDRIVE_GENCPP_TEMPLATES}/msg.h.template
  COMMENT "Generating jackal_msgs/Drive.h from plant/ros/msg/Drive.msg (gen_cpp.py)"
  VERBATIM)
# The Python message too (python3-genpy), so that rosmsg md5, rostopic echo and rosbag
# know jackal_msgs/Drive without Clearpath's packages (PYTHONPATH=<build>/ros/python).
set(AIDRIVE_MSG_PY ${PROJECT_BINARY_DIR}/ros/python/jackal_msgs)
find_program(AIDRIVE_GENPY genmsg_py.py PATHS /usr/lib/genpy NO_DEFAULT_PATH)
set(aidrive_py_outputs)
if(AIDRIVE_GENPY)
  file(MAKE_DIRECTORY ${AIDRIVE_MSG_PY}/msg)
  file(WRITE ${AIDRIVE_MSG_PY}/__init__.py "")
  set(aidrive_py_outputs ${AIDRIVE_MSG_PY}/msg/_Drive.py ${AIDRIVE_MSG_PY}/msg/__init__.py)
  add_custom_command(
    OUTPUT ${aidrive_py_outputs}
    COMMAND ${AIDRIVE_ROS_PYTHON} ${AIDRIVE_GENPY} ${CMAKE_CURRENT_SOURCE_DIR}/msg/Drive.msg
            -Ijackal_msgs:${CMAKE_CURRENT_SOURCE_DIR}/msg -p jackal_msgs -o ${AIDRIVE_MSG_PY}/msg
    COMMAND ${AIDRIVE_ROS_PYTHON} ${AIDRIVE_GENPY} --initpy -p jackal_msgs -o ${AIDRIVE_MSG_PY}/msg
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msg/Drive.msg ${AIDRIVE_GENPY}
    COMMENT "Generating the Python jackal_msgs/Drive (genmsg_py.py)"
    VERBATIM)
endif()
add_custom_target(aidrive_jackal_msgs DEPENDS ${AIDRIVE_DRIVE_H} ${aidrive_py_outputs})

# --- the ROS side, as C++17 ---------------------------------------------------------
# ROS 1 message headers use std::allocator<void>::rebind, removed in C++20: every file
# that includes a ROS header is compiled here as C++17, behind interfaces that use only
# the standard library; the blocks (C++20, engine headers) use those interfaces.
add_library(aidrive_ros_link STATIC
  ros_node.cpp queue_node.cpp jackal_link.cpp drive_listener.cpp sensor_publishers.cpp
  drive_recorder.cpp jackal_bag.cpp bag_writer.cpp signal_publisher.cpp array_recorder.cpp)
add_dependencies(aidrive_ros_link aidrive_jackal_msgs)
set_target_properties(aidrive_ros_link PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
target_compile_options(aidrive_ros_link PRIVATE ${AIDRIVE_WARNINGS})
target_include_directories(aidrive_ros_link PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(aidrive_ros_link SYSTEM PRIVATE ${AIDRIVE_MSG_INCLUDE}
                           ${roscpp_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS}
                           ${AIDRIVE_ROSBAG_INCLUDES} ${std_msgs_INCLUDE_DIRS})
target_link_libraries(aidrive_ros_link PUBLIC fmt::fmt ${roscpp_LIBRARIES}
                      ${sensor_msgs_LIBRARIES} ${AIDRIVE_ROSBAG_LIBRARIES} ${std_msgs_LIBRARIES})
# The ROS-free parts it uses (plant/sensor_latch.*, sensor_checks.*), linked without
# aidrive_plant's C++20 usage requirements.
target_link_libraries(aidrive_ros_link PUBLIC "$<LINK_ONLY:aidrive_plant>")

# --- the block library (C++20, no ROS header) ----------------------------------------
add_library(aidrive_ros
  register.cpp drive_command.cpp local_ros.cpp jackal_ros.cpp ros_drive_source.cpp
  ros_joint_states_sink.cpp ros_imu_sink.cpp jackal_replay_bag.cpp
  ros_publish.cpp)
target_compile_options(aidrive_ros PRIVATE ${AIDRIVE_WARNINGS})
target_link_libraries(aidrive_ros PUBLIC aidrive_engine aidrive_generic aidrive_plant
                      aidrive_ros_link)
# For test_ros and the benchmark: where the node and the build-tree ROS packages are.
target_compile_definitions(aidrive_ros PUBLIC
  AIDRIVE_JACKAL_SIM_NODE="$<TARGET_FILE:jackal_sim_node>"
  AIDRIVE_ROS_PACKAGES="${PROJECT_BINARY_DIR}/ros")

# --- ROS packages in the build tree, for roslaunch, rosrun and rosmsg ---------------
# ROS_PACKAGE_PATH=<build>/ros finds `aidrive_ros` (launch files, jackal_sim_node,
# aidrive) and `jackal_msgs` (msg/Drive.msg, so `rosmsg md5 jackal_msgs/Drive` works).
set(AIDRIVE_ROS_PACKAGES ${PROJECT_BINARY_DIR}/ros)
set(pkg ${AIDRIVE_ROS_PACKAGES}/aidrive_ros)
file(MAKE_DIRECTORY ${pkg}/launch ${AIDRIVE_ROS_PACKAGES}/jackal_msgs/msg)
configure_file(package.xml.in ${pkg}/package.xml @ONLY)
configure_file(setup.sh.in ${AIDRIVE_ROS_PACKAGES}/setup.sh @ONLY)
configure_file(jackal_msgs.package.xml ${AIDRIVE_ROS_PACKAGES}/jackal_msgs/package.xml COPYONLY)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/msg/Drive.msg
     ${AIDRIVE_ROS_PACKAGES}/jackal_msgs/msg/Drive.msg SYMBOLIC)
file(GLOB aidrive_launch_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/launch/*.launch)
foreach(f ${aidrive_launch_files})
  get_filename_component(n ${f} NAME)
  file(CREATE_LINK ${f} ${pkg}/launch/${n} SYMBOLIC)
endforeach()
# The CLI as a launch node (drops roslaunch's __name:= arguments), and the examples and
# diagrams, so that $(find aidrive_ros)/examples/... works and their includes resolve.
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/scripts/aidrive_node ${pkg}/aidrive_node SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/examples ${pkg}/examples SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/diagrams ${pkg}/diagrams SYMBOLIC)

# --- jackal_sim_node: the simulated Jackal on the robot's topics --------------------
add_executable(jackal_sim_node jackal_sim_node.cpp)
target_compile_options(jackal_sim_node PRIVATE ${AIDRIVE_WARNINGS})
target_link_libraries(jackal_sim_node PRIVATE aidrive_ros CLI11::CLI11)
target_compile_definitions(jackal_sim_node PRIVATE
  AIDRIVE_NODE_DIAGRAM="${CMAKE_CURRENT_SOURCE_DIR}/config/jackal_sim_node.yaml")
set_target_properties(jackal_sim_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${pkg})
# `aidrive` beside it, so that launch files can start it as a node of aidrive_ros.
add_custom_command(TARGET jackal_sim_node POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:aidrive> ${pkg}/aidrive VERBATIM)

# --- benchmark: /joint_states -> /cmd_drive latency on loopback ---------------------
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_ros_latency.cpp)
  add_executable(bench_ros_latency bench_ros_latency.cpp)
  target_compile_options(bench_ros_latency PRIVATE ${AIDRIVE_WARNINGS})
  target_link_libraries(bench_ros_latency PRIVATE aidrive_ros)
  target_compile_definitions(bench_ros_latency PRIVATE
    AIDRIVE_CLI_PATH="$<TARGET_FILE:aidrive>"
    AIDRIVE_BENCH_DIAGRAM="${CMAKE_CURRENT_SOURCE_DIR}/config/bench_latency.yaml")
endif()

# test_ros (tests/CMakeLists.txt, defined later) starts jackal_sim_node: build it first.
function(aidrive_ros_test_dependencies)
  if(TARGET test_ros)
    add_dependencies(test_ros jackal_sim_node)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL aidrive_ros_test_dependencies)

// Test support for the ROS tests: this process's master, the programs under test.
// Real components only: roscore, jackal_sim_node and the aidrive CLI, on 127.0.0.1;
// every process is stopped by its pid (plant/ros/local_ros.hpp).
#pragma once

#include <string>

#include "plant/ros/local_ros.hpp"

namespace aidrive::test {

using ros_io::ChildProcess;
using ros_io::free_port;
using ros_io::Ran;
using ros_io::Roscore;
using ros_io::run_program;
using ros_io::TempDir;
using ros_io::wait_until;

/// The master of this test process: started on first use and installed in the
/// environment, so that this process's own ROS node (recorders, probes, blocks
/// run in-process) talks to it. Stopped at exit.
const Roscore& process_master();

/// A roscore of its own (for a test that stops it), with the build's packages.
std::string ros_packages();

/// Paths of the programs under test.
std::string aidrive_cli();
std::string jackal_sim_node();
std::string source_file(const std::string& relative);

}  // namespace aidrive::test

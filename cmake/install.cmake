# `cmake --install build --prefix P`: the CLI, the libraries, the public headers, the
# diagrams and examples, and a CMake package so that a project outside this repository can
#   find_package(aidrive REQUIRED)
#   target_link_libraries(app PRIVATE aidrive::engine aidrive::blocks)      # a program
#   target_link_libraries(my_blocks PRIVATE aidrive::plugin)                 # a CLI plugin
# (docs/extending.md, examples/extending/).
#
# The libraries are static. A program links them; a plugin links none of them (only
# aidrive::plugin, headers and their header-level dependencies) and takes the engine's
# symbols from the `aidrive` executable that loads it (engine/cli/CMakeLists.txt).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(AIDRIVE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/aidrive)
set(AIDRIVE_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/aidrive)

# Clean names under aidrive::.
set_target_properties(aidrive_engine PROPERTIES EXPORT_NAME engine)
set_target_properties(aidrive_expr PROPERTIES EXPORT_NAME expr)
set_target_properties(aidrive_generic PROPERTIES EXPORT_NAME generic)
set_target_properties(aidrive_ai PROPERTIES EXPORT_NAME ai)
set_target_properties(aidrive_plant PROPERTIES EXPORT_NAME plant)
set_target_properties(aidrive_analysis PROPERTIES EXPORT_NAME analysis)
set_target_properties(aidrive_version PROPERTIES EXPORT_NAME version)
set_target_properties(aidrive PROPERTIES EXPORT_NAME cli)

# aidrive::blocks: every stock block library (generic, active inference, the Jackal plant).
add_library(aidrive_blocks INTERFACE)
target_link_libraries(aidrive_blocks INTERFACE aidrive_generic aidrive_ai aidrive_plant)
set_target_properties(aidrive_blocks PROPERTIES EXPORT_NAME blocks)

# aidrive::plugin: what a plugin compiles against (headers, Eigen, fmt), no library.
add_library(aidrive_plugin INTERFACE)
target_include_directories(aidrive_plugin INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${AIDRIVE_INCLUDE_DIR}>)
target_link_libraries(aidrive_plugin INTERFACE Eigen3::Eigen fmt::fmt)
set_target_properties(aidrive_plugin PROPERTIES EXPORT_NAME plugin)

install(TARGETS aidrive aidrive_engine aidrive_expr aidrive_generic aidrive_ai aidrive_plant aidrive_analysis
                aidrive_version
                aidrive_blocks aidrive_plugin
        EXPORT aidriveTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Public headers, in the layout block code includes them by ("engine/block.hpp").
foreach(dir engine expr blocks/generic blocks/ai plant analysis)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${AIDRIVE_INCLUDE_DIR}/${dir}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "cli" EXCLUDE PATTERN "ros" EXCLUDE
          PATTERN "ros2" EXCLUDE)
endforeach()

# Diagrams and examples as data; their relative includes (../diagrams/...) still resolve.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/diagrams ${PROJECT_SOURCE_DIR}/examples
        DESTINATION ${CMAKE_INSTALL_DATADIR}/aidrive USE_SOURCE_PERMISSIONS)

install(EXPORT aidriveTargets NAMESPACE aidrive:: DESTINATION ${AIDRIVE_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/aidriveConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/aidriveConfig.cmake
                              INSTALL_DESTINATION ${AIDRIVE_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
# The plugin check demands the exact version, so the package promises no more than that.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aidriveConfigVersion.cmake
                                 COMPATIBILITY ExactVersion)
install(FILES ${PROJECT_BINARY_DIR}/aidriveConfig.cmake
              ${PROJECT_BINARY_DIR}/aidriveConfigVersion.cmake
        DESTINATION ${AIDRIVE_CMAKE_DIR})

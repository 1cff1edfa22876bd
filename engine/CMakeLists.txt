# The engine: block contract, diagram building, simulation, loading, logging.
# Knows nothing of active inference or of the Jackal.
# The solvers: one file each under solvers/, listed once in solvers/registry.cpp
# (the glob, so that adding one is that file and that line).
file(GLOB aidrive_solver_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/solvers/*.cpp)
add_library(aidrive_engine
  block.cpp params.cpp registry.cpp diagram.cpp diagram_jacobian.cpp simulator.cpp
  eigen_linear_solver.cpp rational.cpp
  csv_log.cpp loader.cpp process_exit.cpp suggest.cpp plugins.cpp signal_ref.cpp
  ${aidrive_solver_sources})
# engine/api_version.hpp (AIDRIVE_VERSION, checked when a plugin is loaded) is the project version.
file(STRINGS api_version.hpp aidrive_version_line REGEX "^#define AIDRIVE_VERSION ")
if(NOT aidrive_version_line STREQUAL "#define AIDRIVE_VERSION \"${PROJECT_VERSION}\"")
  message(FATAL_ERROR "engine/api_version.hpp says '${aidrive_version_line}', the project is "
                      "version ${PROJECT_VERSION}: make them agree")
endif()
# Block code includes "engine/block.hpp", "blocks/generic/gain.hpp", ...: the source tree in
# the build, <prefix>/include/aidrive once installed (cmake/install.cmake).
target_include_directories(aidrive_engine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/aidrive>)
# `include:` paths that are not found beside the including file are looked for here.
set_source_files_properties(loader.cpp PROPERTIES
  COMPILE_DEFINITIONS "AIDRIVE_DIAGRAMS_DIR=\"${PROJECT_SOURCE_DIR}/diagrams\"")
target_compile_options(aidrive_engine PRIVATE ${AIDRIVE_WARNINGS})
aidrive_precompile(aidrive_engine)
target_link_libraries(aidrive_engine
  PUBLIC Eigen3::Eigen fmt::fmt
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixdense_shared yaml-cpp ${CMAKE_DL_LIBS})

# aidrive's version and git commit, regenerated at every build (cmake/version_info.cmake
# rewrites the source only when the commit or the dirty flag changed).
set(AIDRIVE_VERSION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp)
add_custom_target(aidrive_version_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${AIDRIVE_VERSION_SOURCE}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version_info.cmake
  BYPRODUCTS ${AIDRIVE_VERSION_SOURCE}
  COMMENT "Reading the git commit for aidrive --version")
add_library(aidrive_version STATIC version.cpp ${AIDRIVE_VERSION_SOURCE})
add_dependencies(aidrive_version aidrive_version_info)
target_include_directories(aidrive_version PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/aidrive>)
target_compile_options(aidrive_version PRIVATE ${AIDRIVE_WARNINGS})
target_link_libraries(aidrive_version PRIVATE fmt::fmt)

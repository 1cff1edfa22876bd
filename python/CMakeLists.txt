# The Python package `aidrive` (docs/python.md): python/aidrive/__init__.py, the public API
# in Python, over the extension module aidrive._aidrive (aidrive_module.cpp, pybind11), which
# runs diagrams in-process and reads logs, records and study tables with the engine's own
# readers. The build puts the package in <build>/python/aidrive (PYTHONPATH=build/python);
# `cmake --install` puts it in <prefix>/${AIDRIVE_PYTHON_INSTALL_DIR}.

# The extension is a shared object: the static libraries it links are compiled as position
# independent code (-fno-semantic-interposition keeps gcc inlining across their functions as
# it does in an executable, where -fPIE lets it).
set(aidrive_python_libs aidrive_engine aidrive_version aidrive_expr aidrive_analysis aidrive_generic aidrive_ai
    aidrive_plant)
set_target_properties(${aidrive_python_libs} PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  foreach(lib ${aidrive_python_libs})
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endforeach()
endif()

pybind11_add_module(aidrive_python MODULE aidrive_module.cpp)
set_target_properties(aidrive_python PROPERTIES
  OUTPUT_NAME _aidrive
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/aidrive)
target_compile_options(aidrive_python PRIVATE ${AIDRIVE_WARNINGS})
target_link_libraries(aidrive_python PRIVATE aidrive_engine aidrive_analysis aidrive_generic
                      aidrive_ai aidrive_plant fmt::fmt yaml-cpp)
# Plugins (engine/plugin.hpp) take the engine's symbols from the program that loads them:
# every aidrive library is linked whole, as into the CLI, and aidrive/__init__.py loads the
# extension with RTLD_GLOBAL.
target_link_options(aidrive_python PRIVATE
  "LINKER:--whole-archive"
  $<TARGET_FILE:aidrive_engine> $<TARGET_FILE:aidrive_expr> $<TARGET_FILE:aidrive_generic> $<TARGET_FILE:aidrive_ai>
  $<TARGET_FILE:aidrive_plant> $<TARGET_FILE:aidrive_analysis>
  "LINKER:--no-whole-archive")

# The pure-Python part, copied beside the extension at every build.
set(aidrive_python_sources ${CMAKE_CURRENT_SOURCE_DIR}/aidrive/__init__.py)
add_custom_command(TARGET aidrive_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${aidrive_python_sources}
          ${PROJECT_BINARY_DIR}/python/aidrive/
  COMMENT "Copying the aidrive Python package to ${PROJECT_BINARY_DIR}/python/aidrive")
# Changes of the .py files also re-run the copy.
set_property(TARGET aidrive_python APPEND PROPERTY LINK_DEPENDS ${aidrive_python_sources})

# Debian's python3 searches /usr/local/lib/python3.X/dist-packages, so with the default
# prefix `import aidrive` works without PYTHONPATH.
set(AIDRIVE_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "where `cmake --install` puts the aidrive Python package, relative to the prefix")
install(TARGETS aidrive_python LIBRARY DESTINATION ${AIDRIVE_PYTHON_INSTALL_DIR}/aidrive)
install(FILES ${aidrive_python_sources} DESTINATION ${AIDRIVE_PYTHON_INSTALL_DIR}/aidrive)

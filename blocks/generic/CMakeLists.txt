# Generic blocks: sources, math, discrete and linear systems.
file(GLOB AIDRIVE_GENERIC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(aidrive_generic ${AIDRIVE_GENERIC_SOURCES})
target_compile_options(aidrive_generic PRIVATE ${AIDRIVE_WARNINGS})
aidrive_precompile(aidrive_generic)
target_link_libraries(aidrive_generic PUBLIC aidrive_engine aidrive_expr)

# Active inference blocks: generalizer, errors, gradients, layer, kinematic map.
file(GLOB AIDRIVE_AI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(aidrive_ai ${AIDRIVE_AI_SOURCES})
target_compile_options(aidrive_ai PRIVATE ${AIDRIVE_WARNINGS})
aidrive_precompile(aidrive_ai)
target_link_libraries(aidrive_ai PUBLIC aidrive_engine aidrive_expr)

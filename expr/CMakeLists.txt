# Expressions compiled to an evaluation tape with exact Jacobians (forward-mode AD).
# Knows nothing of blocks or active inference; uses the engine's "did you mean".
add_library(aidrive_expr expr.cpp parameters.cpp)
target_compile_options(aidrive_expr PRIVATE ${AIDRIVE_WARNINGS})
aidrive_precompile(aidrive_expr)
target_link_libraries(aidrive_expr PUBLIC aidrive_engine)

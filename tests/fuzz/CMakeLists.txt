# libFuzzer target for the diagram loader and the --set parser (docs/hardening.md).
# Configured by -DAIDRIVE_FUZZ=ON with clang++: the top-level CMakeLists then compiles
# every library with coverage instrumentation, AddressSanitizer and
# UndefinedBehaviorSanitizer. scripts/test.sh builds it in build-san/, the tree of the
# sanitized tests, which link the same objects without libFuzzer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AIDRIVE_FUZZ needs clang++ and libFuzzer (Debian: clang libclang-rt-14-dev): "
                      "configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
add_executable(fuzz_diagram fuzz_diagram.cpp)
target_compile_options(fuzz_diagram PRIVATE ${AIDRIVE_WARNINGS})
target_link_options(fuzz_diagram PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_diagram PRIVATE aidrive_engine aidrive_generic aidrive_ai aidrive_plant)

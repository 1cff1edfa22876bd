# Benchmarks: built and run by scripts/bench.sh in its own Release tree (never by
# ctest); left out of the default build, which CI builds from scratch.
file(GLOB AIDRIVE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${AIDRIVE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  target_compile_options(${name} PRIVATE ${AIDRIVE_WARNINGS})
  target_link_libraries(${name} PRIVATE aidrive_engine aidrive_expr aidrive_analysis aidrive_generic aidrive_ai aidrive_plant)
endforeach()

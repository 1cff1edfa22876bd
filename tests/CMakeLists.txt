include(Catch)
# Shared Catch2 main and test helpers.
add_library(aidrive_test_main STATIC support/catch_main.cpp support/sim_helpers.cpp
            support/alloc_counter.cpp support/cli_helpers.cpp support/jacobian_check.cpp)
target_compile_options(aidrive_test_main PRIVATE ${AIDRIVE_WARNINGS})
target_link_libraries(aidrive_test_main PUBLIC Catch2::Catch2 aidrive_engine aidrive_analysis aidrive_generic
                      aidrive_ai aidrive_plant)
target_compile_definitions(aidrive_test_main PUBLIC
  AIDRIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AIDRIVE_CLI="$<TARGET_FILE:aidrive>")
# Sanitizers replace the allocator, so a sanitized build cannot count; elsewhere a build
# that requires everything fails the allocation tests instead of warning.
if(AIDRIVE_REQUIRE_ALL AND NOT AIDRIVE_SANITIZE)
  target_compile_definitions(aidrive_test_main PUBLIC AIDRIVE_REQUIRE_ALLOCATION_COUNTING=1)
endif()

# One test executable per area; each area's folder holds its *.cpp files.
# Tests tagged [no-asan] (expensive end-to-end checks whose parts are tested
# cheaply elsewhere) run in the normal build only: the sanitized build, which is
# ~3x slower (stage 2 of scripts/test.sh), does not discover them.
if(AIDRIVE_SANITIZE)
  set(aidrive_test_spec TEST_SPEC "~[.]~[no-asan]")
endif()
function(aidrive_test_area area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(sources)
    add_executable(test_${area} ${sources})
    target_compile_options(test_${area} PRIVATE ${AIDRIVE_WARNINGS})
    if(AIDRIVE_SANITIZE)
      # The tests' own TUs (Catch's assertion templates) compile a third faster at -O0;
      # the libraries they test keep the tree's -O1, where the run time is spent.
      target_compile_options(test_${area} PRIVATE -O0)
    endif()
    target_link_libraries(test_${area} PRIVATE aidrive_test_main ${ARGN})
    add_dependencies(test_${area} aidrive)
    catch_discover_tests(test_${area} TEST_PREFIX "${area}: " WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         ${aidrive_test_spec}
                         PROPERTIES TIMEOUT 600)
  endif()
endfunction()

aidrive_test_area(engine SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                  SUNDIALS::sunmatrixdense_shared)  # the linear solver is tested through SUNDIALS
aidrive_test_area(blocks)
aidrive_test_area(ai)
aidrive_test_area(expr aidrive_expr)
aidrive_test_area(plant)
if(TARGET aidrive_tune)
  aidrive_test_area(cli aidrive_tune)  # tune.cpp tests `aidrive tune` (AIDRIVE_WITH_TUNE)
else()
  aidrive_test_area(cli)
endif()
aidrive_test_area(hardening)
if(TARGET aidrive_tune)
  aidrive_test_area(analysis aidrive_tune)  # tune*.cpp test `aidrive tune` (AIDRIVE_WITH_TUNE)
else()
  aidrive_test_area(analysis)
endif()
aidrive_test_area(thesis)
if(TARGET aidrive_fit)
  aidrive_test_area(fit aidrive_fit)
endif()
if(TARGET aidrive_ros)
  aidrive_test_area(ros aidrive_ros)
endif()
if(TARGET aidrive_ros2)
  # The process helpers of the ROS tests (POSIX only, no ROS): compiled in, so that the
  # DDS tests do not need ROS 1.
  aidrive_test_area(ros2 aidrive_ros2)
  target_sources(test_ros2 PRIVATE ${PROJECT_SOURCE_DIR}/plant/ros/local_ros.cpp)
endif()

# `aidrive study --on slurm` and `aidrive tune --on slurm` on a one-node SLURM cluster of its own (docs/cluster.md), which
# tests/slurm/with_cluster.sh starts (scripts/slurm-local.sh) and always stops: one ctest for
# all of test_slurm's cases, so that the cluster starts once. Only where SLURM is installed;
# scripts/test.sh leaves it out of the sanitizer stage.
find_program(AIDRIVE_SBATCH sbatch)
find_program(AIDRIVE_SLURMCTLD slurmctld PATHS /usr/sbin /sbin)
if(AIDRIVE_SBATCH AND AIDRIVE_SLURMCTLD)
  add_executable(test_slurm slurm/cluster.cpp)
  target_compile_options(test_slurm PRIVATE ${AIDRIVE_WARNINGS})
  target_link_libraries(test_slurm PRIVATE aidrive_test_main)
  add_dependencies(test_slurm aidrive)
  set(slurm_test "slurm: on a one-node cluster a study equals the local run byte for byte, a failed task is reported and retried alone, Ctrl-C cancels and resumes, and a tune ends as the local one")
  add_test(NAME "${slurm_test}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/with_cluster.sh ${PROJECT_SOURCE_DIR} 240
                   $<TARGET_FILE:test_slurm>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # PROCESSORS 2: the cluster runs two tasks at once (one per core), so ctest -j2 runs
  # nothing beside it (the ROS stop-path tests' 1 s master timeouts missed under that load).
  set_tests_properties("${slurm_test}" PROPERTIES TIMEOUT 300 LABELS slurm SKIP_RETURN_CODE 77
                       PROCESSORS 2)
  set(slurm_local "slurm: slurm-local.sh keeps a running cluster on a second start, restarts from a stale directory, listens on loopback only and stop ends every process")
  add_test(NAME "${slurm_local}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/local_cluster.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties("${slurm_local}" PROPERTIES TIMEOUT 120 LABELS slurm SKIP_RETURN_CODE 77)
elseif(AIDRIVE_REQUIRE_ALL AND NOT AIDRIVE_SANITIZE)
  message(FATAL_ERROR "aidrive: AIDRIVE_REQUIRE_ALL=ON needs SLURM (slurm-wlm: sbatch, slurmctld) for the slurm: tests")
else()
  message(STATUS "SLURM (sbatch, slurmctld) not found: the slurm: test is left out")
endif()

# The repository stands alone (tests/repo/standalone.sh): no tracked file cites a path of
# a development machine or notes that are not in the repository; --self checks the check.
add_test(NAME "repo: no tracked file cites a machine's path or notes outside the repository"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/repo/standalone.sh ${PROJECT_SOURCE_DIR})
add_test(NAME "repo: the standalone check catches each kind of citation and allows the temporary directory in code"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/repo/standalone.sh --self)

# The mutation check (tests/mutation/run.sh, docs/hardening.md): each deliberate fault of
# tests/mutation/mutations.txt must fail its tests (about 50 s); a build that requires
# everything also requires test_ros's faults to run.
if(AIDRIVE_REQUIRE_ALL)
  set(mutation_require_all --require-all)
endif()
add_test(NAME "mutation: every fault of tests/mutation/mutations.txt fails its tests"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mutation/run.sh ${mutation_require_all}
                 ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties("mutation: every fault of tests/mutation/mutations.txt fails its tests"
                     PROPERTIES TIMEOUT 300)

add_subdirectory(bench)

# The Python package (python/, docs/python.md), by pytest: one ctest per file, run from the
# source tree against the package in the build tree.
if(TARGET aidrive_python)
  set(python_tests
    "test_run.py|a run's arrays match the CLI's log, overrides apply, errors are InputError and RuntimeError, the GIL is released"
    "test_load.py|load and load_study read back a run folder and a study table with units and records"
    "test_interrupt.py|Ctrl-C stops a run with KeyboardInterrupt and a complete log"
    "test_example.py|examples/python/sweep.py runs a sweep and draws its figure")
  foreach(entry IN LISTS python_tests)
    string(REPLACE "|" ";" entry "${entry}")
    list(GET entry 0 file)
    list(GET entry 1 name)
    add_test(NAME "python: ${name}"
             COMMAND ${AIDRIVE_PYTHON} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/${file}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties("python: ${name}" PROPERTIES TIMEOUT 120 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;AIDRIVE_CLI=$<TARGET_FILE:aidrive>;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

# Plugin fixtures (tests/engine/plugins.cpp): shared libraries that use nothing of the engine,
# so that test_engine (which does not export its symbols as the CLI does) can load them.
foreach(fixture wrong_version no_entry_point register_count)
  add_library(aidrive_fixture_${fixture} MODULE plugin_fixtures/${fixture}.cpp)
  target_compile_options(aidrive_fixture_${fixture} PRIVATE ${AIDRIVE_WARNINGS})
  target_link_libraries(aidrive_fixture_${fixture} PRIVATE aidrive_plugin)
  add_dependencies(test_engine aidrive_fixture_${fixture})
  add_dependencies(test_cli aidrive_fixture_${fixture})
endforeach()
target_compile_definitions(test_cli PRIVATE
  AIDRIVE_FIXTURE_REGISTER_COUNT="$<TARGET_FILE:aidrive_fixture_register_count>")
target_compile_definitions(test_engine PRIVATE
  AIDRIVE_FIXTURE_WRONG_VERSION="$<TARGET_FILE:aidrive_fixture_wrong_version>"
  AIDRIVE_FIXTURE_NO_ENTRY="$<TARGET_FILE:aidrive_fixture_no_entry_point>"
  AIDRIVE_FIXTURE_REGISTER_COUNT="$<TARGET_FILE:aidrive_fixture_register_count>")
target_link_libraries(test_engine PRIVATE ${CMAKE_DL_LIBS})

# An out-of-tree block against the installed package and the stock CLI (examples/extending).
# Not in the sanitizer build: the consumer links the instrumented libraries without the
# sanitizer runtime, and what this tests is the packaging, which is the same there.
if(NOT AIDRIVE_SANITIZE)
  add_test(NAME "extending: an out-of-tree block builds against the installed package and runs through the API and the CLI plugin"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/extending/run_extending.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties("extending: an out-of-tree block builds against the installed package and runs through the API and the CLI plugin"
                       PROPERTIES TIMEOUT 300)
  if(TARGET aidrive_python)  # ... and through the installed Python package
    set_tests_properties("extending: an out-of-tree block builds against the installed package and runs through the API and the CLI plugin"
                         PROPERTIES ENVIRONMENT
                         "AIDRIVE_PYTHON=${AIDRIVE_PYTHON};AIDRIVE_PYTHON_DIR=${AIDRIVE_PYTHON_INSTALL_DIR}")
  endif()
endif()

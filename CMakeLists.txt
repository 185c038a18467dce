cmake_minimum_required(VERSION 3.18)
project(stribeck VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(STRIBECK_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(STRIBECK_PETSC "Build the PETSc KSP backend" ON)
option(STRIBECK_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
if(STRIBECK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(STRIBECK_WERROR)
  add_compile_options(-Werror)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Catch2 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
# HDF5 through pkg-config: CMake's FindHDF5 on Debian 12 hands the linker a bare "-lhdf5" for the serial
# library, which lives in a subdirectory of its own (hdf5/serial), so the link fails.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
find_package(CHOLMOD REQUIRED)  # cmake/FindCHOLMOD.cmake
find_package(ZLIB REQUIRED)     # CRC-32 of checkpoints (core/binary_archive.cpp); HDF5 depends on it already
if(STRIBECK_PETSC)
  pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET petsc)
  find_package(MPI REQUIRED COMPONENTS C)
endif()

# The layer rule (docs/model.md §8), checked before anything compiles: an include that runs back up fails
# the build. The same order is what the libraries below link in.
add_custom_target(check_layers ALL
                  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers.cmake
                  COMMENT "Checking the layer rule")

# One library per folder, each linking only the folders below it.
function(stribeck_layer name)
  file(GLOB sources CONFIGURE_DEPENDS ${name}/*.cpp)
  if(name STREQUAL "solver" AND NOT STRIBECK_PETSC)
    list(FILTER sources EXCLUDE REGEX "solver/petsc_.*\\.cpp$")
  endif()
  add_library(stribeck_${name} STATIC ${sources})
  target_include_directories(stribeck_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(stribeck_${name} PUBLIC ${ARGN})
  add_dependencies(stribeck_${name} check_layers)
endfunction()
stribeck_layer(core Eigen3::Eigen ZLIB::ZLIB)
target_compile_definitions(stribeck_core PUBLIC STRIBECK_VERSION="${PROJECT_VERSION}")
if(STRIBECK_PETSC)
  target_compile_definitions(stribeck_core PUBLIC STRIBECK_HAVE_PETSC=1)
endif()
stribeck_layer(geometry stribeck_core)
stribeck_layer(physics stribeck_geometry)
stribeck_layer(assembly stribeck_physics)
stribeck_layer(solver stribeck_core CHOLMOD::CHOLMOD ${CMAKE_DL_LIBS})
if(STRIBECK_PETSC)
  target_link_libraries(stribeck_solver PUBLIC PkgConfig::PETSC MPI::MPI_C)
endif()
stribeck_layer(engine stribeck_assembly stribeck_solver)
# io reads the registered interactions' sections (physics/interaction_registry.hpp), so it sits above physics.
stribeck_layer(io stribeck_physics PkgConfig::HDF5 toml11::toml11 nlohmann_json::nlohmann_json)
stribeck_layer(run stribeck_engine stribeck_io)
# What the executable, the tests and the benchmarks link: every layer.
add_library(stribeck_all INTERFACE)
target_link_libraries(stribeck_all INTERFACE stribeck_run)
# Interactions register themselves from their own source files (physics/interaction_registry.hpp), which nothing
# else references: link the physics library whole, or the linker would drop those registrations.
target_link_options(stribeck_all INTERFACE "LINKER:--whole-archive" "$<TARGET_FILE:stribeck_physics>"
                    "LINKER:--no-whole-archive")

file(GLOB APP_SOURCES CONFIGURE_DEPENDS app/*.cpp)
if(STRIBECK_SANITIZE)
  # Leak suppressions for Open MPI (cmake/sanitizer_defaults.cpp), in every executable the tests start.
  set(SANITIZER_DEFAULTS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/sanitizer_defaults.cpp)
endif()
add_executable(stribeck ${APP_SOURCES} ${SANITIZER_DEFAULTS})
target_link_libraries(stribeck PRIVATE stribeck_all CLI11::CLI11)
# Where a finished scan finds tools/plot_flow_curve.py when the binary is not installed (app/scan_picture.cpp).
target_compile_definitions(stribeck PRIVATE STRIBECK_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tools")

enable_testing()
include(Catch)
add_library(catch_main STATIC tests/catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

file(GLOB TEST_SOURCES CONFIGURE_DEPENDS tests/test_*.cpp)
add_executable(stribeck_tests ${TEST_SOURCES} ${SANITIZER_DEFAULTS})
target_link_libraries(stribeck_tests PRIVATE stribeck_all catch_main)
target_compile_definitions(stribeck_tests PRIVATE STRIBECK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                           STRIBECK_BINARY="$<TARGET_FILE:stribeck>")
add_dependencies(stribeck_tests stribeck)
# Open MPI does not free what it allocates at finalize; a sanitizer build suppresses its leaks by library
# (cmake/sanitizer_defaults.cpp), so the tests that start MPI keep leak checks of our own code.
set(MPI_TEST_ENVIRONMENT "")
catch_discover_tests(stribeck_tests TEST_SPEC "~[stability]~[petsc]~[slurm]" PROPERTIES LABELS unit)
catch_discover_tests(stribeck_tests TEST_SPEC "[petsc]~[stability]~[slurm]" TEST_PREFIX "petsc:"
                     PROPERTIES LABELS unit ENVIRONMENT "${MPI_TEST_ENVIRONMENT}")

# The same suite on another floating-point path: OpenBLAS picks its kernels by CPU, so CHOLMOD's
# round-off differs between machines. Rerunning every unit test with the Nehalem (SSE-only) kernels
# catches a test that depends on one machine's round-off, e.g. on the path of a chaotic many-body run.
catch_discover_tests(stribeck_tests TEST_SPEC "~[stability]~[petsc]~[fuzz]~[slurm]" TEST_PREFIX "fp-path:"
                     PROPERTIES LABELS "unit;fp-path" ENVIRONMENT "OPENBLAS_CORETYPE=Nehalem")

# Long runs: outside the default suite (ctest -L stability).
catch_discover_tests(stribeck_tests TEST_SPEC "[stability]" TEST_PREFIX "stability:" PROPERTIES LABELS stability)

# A scan through a real Slurm (ctest -L slurm; outside the default suite): a single-node cluster on this machine,
# installed if missing and started under the build tree before the tests, stopped after them (needs root).
set(SLURM_TEST_CLUSTER ${CMAKE_CURRENT_BINARY_DIR}/slurm-cluster)
add_test(NAME slurm_cluster_start COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm/cluster.sh start ${SLURM_TEST_CLUSTER})
add_test(NAME slurm_cluster_stop COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm/cluster.sh stop ${SLURM_TEST_CLUSTER})
set_tests_properties(slurm_cluster_start PROPERTIES LABELS slurm FIXTURES_SETUP slurm_cluster TIMEOUT 600)
set_tests_properties(slurm_cluster_stop PROPERTIES LABELS slurm FIXTURES_CLEANUP slurm_cluster TIMEOUT 60)
catch_discover_tests(stribeck_tests TEST_SPEC "[slurm]" TEST_PREFIX "slurm:"
                     PROPERTIES LABELS slurm FIXTURES_REQUIRED slurm_cluster TIMEOUT 900
                     ENVIRONMENT "SLURM_CONF=${SLURM_TEST_CLUSTER}/slurm.conf")

# Two MPI ranks give the serial η_r (ctest -L mpi); in the default suite.
if(STRIBECK_PETSC)
  add_test(NAME mpi_matches_serial
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi_matches_serial.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:stribeck>
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/mpi_scene.toml ${CMAKE_CURRENT_BINARY_DIR}/mpi_matches_serial)
  set_tests_properties(mpi_matches_serial PROPERTIES LABELS mpi TIMEOUT 60 ENVIRONMENT "${MPI_TEST_ENVIRONMENT}")
  # Distributed assembly (docs/model.md §7.3.2): 2 ranks against 1 over 50 steps, a 2-rank checkpoint resumed
  # on 1, 2 and 3 ranks, and a system assembled in parts solved on 2 and 3 ranks.
  add_test(NAME mpi_distributed_run
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/distributed_run_matches_serial.sh ${MPIEXEC_EXECUTABLE}
                   $<TARGET_FILE:stribeck> ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/restart_scene.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/distributed_run)
  set_tests_properties(mpi_distributed_run PROPERTIES LABELS mpi TIMEOUT 120 ENVIRONMENT "${MPI_TEST_ENVIRONMENT}")
  foreach(ranks 2 3)
    add_test(NAME mpi_distributed_solve_${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n ${ranks} $<TARGET_FILE:stribeck_tests> "[mpi]")
    set_tests_properties(mpi_distributed_solve_${ranks} PROPERTIES LABELS mpi TIMEOUT 120
                         ENVIRONMENT "${MPI_TEST_ENVIRONMENT}")
  endforeach()
endif()

# A libFuzzer harness for the TOML scene reader (docs/input-guarantees.md), built from the reader's own
# sources with clang's fuzzer and sanitizers: CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DSTRIBECK_FUZZ=ON
# && cmake --build build-fuzz --target stribeck_fuzz_scene_reader.
option(STRIBECK_FUZZ "Build the libFuzzer harness tests/fuzz/fuzz_scene_reader.cpp (clang only)" OFF)
if(STRIBECK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STRIBECK_FUZZ needs clang++ for libFuzzer: configure with CXX=clang++")
  endif()
  # The physics sources too: the interaction sections are their registrations.
  file(GLOB FUZZ_PHYSICS_SOURCES CONFIGURE_DEPENDS physics/*.cpp)
  add_executable(stribeck_fuzz_scene_reader tests/fuzz/fuzz_scene_reader.cpp io/scene_reader.cpp io/toml_text.cpp
                 io/toml_numbers.cpp io/toml_parse.cpp io/user_path.cpp io/configuration_file.cpp io/configuration_checks.cpp
                 core/binary_archive.cpp geometry/lees_edwards_box.cpp ${FUZZ_PHYSICS_SOURCES})
  target_include_directories(stribeck_fuzz_scene_reader PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(stribeck_fuzz_scene_reader PRIVATE Eigen3::Eigen ZLIB::ZLIB)
  target_compile_options(stribeck_fuzz_scene_reader PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(stribeck_fuzz_scene_reader PRIVATE -fsanitize=fuzzer,address,undefined)
endif()

# The layer rule holds, and its check catches an include that runs back up.
add_test(NAME layer_rule_holds COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers.cmake)
add_test(NAME layer_check_catches_a_back_up_include
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/layer_violation.sh ${CMAKE_COMMAND} ${CMAKE_CURRENT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/layer_violation)
set_tests_properties(layer_rule_holds layer_check_catches_a_back_up_include PROPERTIES LABELS "unit;layers")

# Installed where a user expects it: the binary in bin/, the bundled scenes and the plotting tools in
# share/stribeck/. A test installs into a temporary prefix and runs the installed binary.
install(TARGETS stribeck RUNTIME DESTINATION bin)
install(DIRECTORY cases/ DESTINATION share/stribeck/cases)
file(GLOB TOOL_SCRIPTS CONFIGURE_DEPENDS tools/*.py)
install(PROGRAMS ${TOOL_SCRIPTS} DESTINATION share/stribeck/tools)
add_test(NAME installed_binary_runs_a_bundled_scene
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_runs.sh ${CMAKE_COMMAND} ${CMAKE_CURRENT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install_test)
set_tests_properties(installed_binary_runs_a_bundled_scene PROPERTIES LABELS "unit;install" TIMEOUT 120)

# The Quickstart's run resumes after an interruption and keeps a completed run.
add_test(NAME run_default_resumes_and_keeps
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_default_resumes.sh ${CMAKE_CURRENT_SOURCE_DIR}
                 $<TARGET_FILE:stribeck> ${CMAKE_CURRENT_BINARY_DIR}/run_default_test)
set_tests_properties(run_default_resumes_and_keeps PROPERTIES LABELS "unit;scripts" TIMEOUT 180)

# Each benchmark is a program of its own: bench/bench_engine.cpp -> stribeck_bench_engine.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
foreach(bench_source ${BENCH_SOURCES})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(stribeck_${bench_name} ${bench_source})
  target_link_libraries(stribeck_${bench_name} PRIVATE stribeck_all)
endforeach()

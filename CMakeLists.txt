cmake_minimum_required(VERSION 3.16)
project(coralsph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(CORALSPH_NATIVE "Tune for the build machine (-march=native); OFF for a portable binary" ON)
option(CORALSPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CORALSPH_TESTS "Build the test suite" ON)
# One run over many processes (mpirun -np N coralsph CASE.yaml, docs/parallel.md):
# auto builds with MPI where Open MPI's development files are installed.
set(CORALSPH_MPI auto CACHE STRING "Build with MPI: auto, ON or OFF")
set_property(CACHE CORALSPH_MPI PROPERTY STRINGS auto ON OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(yaml-cpp REQUIRED)
if(CORALSPH_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS C)
elseif(CORALSPH_MPI STREQUAL "auto")
  find_package(MPI QUIET COMPONENTS C)
endif()
# With MPI, parallel HDF5 (libhdf5-openmpi-dev) where it is installed: the
# ranks write each snapshot together (output/snapshots.hpp); else the serial
# library, and the root writes what it gathered.
if(MPI_C_FOUND)
  set(HDF5_PREFER_PARALLEL TRUE)
endif()
find_package(HDF5 REQUIRED COMPONENTS C)
set(CORALSPH_COLLECTIVE_HDF5 OFF)
if(MPI_C_FOUND AND HDF5_IS_PARALLEL)
  set(CORALSPH_COLLECTIVE_HDF5 ON)
endif()
if(MPI_C_FOUND)
  message(STATUS "coralsph: built with MPI (${MPI_C_LIBRARY_VERSION_STRING}); snapshots written "
                 "collectively: ${CORALSPH_COLLECTIVE_HDF5}")
else()
  message(STATUS "coralsph: built without MPI (one process per run)")
endif()

# The mixed-precision pair loop's lanes (kPairLanes, include/coralsph/fluid/interactions.hpp):
# 8 floats (256-bit vectors), or 16 (512-bit) on AMD Zen 5 (family 26 with
# AVX-512), whose 512-bit units suit them; Intel's AVX-512 does not gain
# (docs/performance.md). auto reads the build machine, as -march=native does.
set(CORALSPH_PAIR_LANES auto CACHE STRING "Lanes of the mixed-precision pair loop: auto, 8 or 16")
set_property(CACHE CORALSPH_PAIR_LANES PROPERTY STRINGS auto 8 16)
if(CORALSPH_PAIR_LANES STREQUAL "auto")
  set(coralsph_lanes 8)
  if(CORALSPH_NATIVE AND EXISTS /proc/cpuinfo)
    file(STRINGS /proc/cpuinfo cpu_vendor REGEX "^vendor_id" LIMIT_COUNT 1)
    file(STRINGS /proc/cpuinfo cpu_family REGEX "^cpu family" LIMIT_COUNT 1)
    file(STRINGS /proc/cpuinfo cpu_flags REGEX "^flags" LIMIT_COUNT 1)
    string(REGEX MATCH "[0-9]+" cpu_family "${cpu_family}")
    if(cpu_vendor MATCHES "AuthenticAMD" AND cpu_family GREATER_EQUAL 26 AND cpu_flags MATCHES "[ \t]avx512f([ \t]|$)")
      set(coralsph_lanes 16)
    endif()
  endif()
elseif(CORALSPH_PAIR_LANES STREQUAL "8" OR CORALSPH_PAIR_LANES STREQUAL "16")
  set(coralsph_lanes ${CORALSPH_PAIR_LANES})
else()
  message(FATAL_ERROR "CORALSPH_PAIR_LANES: expected auto, 8 or 16, got '${CORALSPH_PAIR_LANES}'")
endif()
message(STATUS "coralsph: the mixed-precision pair loop runs ${coralsph_lanes} lanes (CORALSPH_PAIR_LANES=${CORALSPH_PAIR_LANES})")

# The solver (core/ and fluid/, docs/model.md §2), compiled once per
# dimension from the same sources: coralsph_solver (2D), which every other
# layer builds on, and coralsph_solver_3d. CORALSPH_DIMENSION (core/vec.hpp)
# is the one difference; each build's names live in their own inline
# namespace, so that a binary may link both.
set(CORALSPH_SOLVER_SOURCES
  src/core/kernel.cpp
  src/core/particles.cpp
  src/core/neighbours.cpp
  src/fluid/interactions.cpp
  src/fluid/pair_fields.cpp
  src/fluid/pair_loop_double.cpp
  src/fluid/pair_loop_lanes.cpp
  src/fluid/boundary_fields.cpp
  src/fluid/density_and_pressure.cpp
  src/fluid/food_transport.cpp
  src/fluid/integrator.cpp
  src/fluid/solver.cpp
  src/core/shapes.cpp
  src/fluid/forces_on_bodies.cpp
  src/fluid/open_boundaries.cpp
  src/parallel/domain_slabs.cpp
)

# The compile settings every coralsph library shares.
function(coralsph_compile_settings target)
  target_include_directories(${target} PUBLIC include)
  target_compile_definitions(${target} PUBLIC CORALSPH_VERSION="${PROJECT_VERSION}" CORALSPH_PAIR_LANES=${coralsph_lanes})
  # No errno from sqrt: lets the pair loops vectorise (we never read errno).
  target_compile_options(${target} PUBLIC -Wall -Wextra -fno-math-errno)
  if(CORALSPH_NATIVE)
    target_compile_options(${target} PUBLIC -march=native)
  endif()
  if(CORALSPH_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()

# The processes of a run (parallel/communicator.hpp): the one place MPI is called.
add_library(coralsph_parallel src/parallel/communicator.cpp)
coralsph_compile_settings(coralsph_parallel)
if(MPI_C_FOUND)
  target_compile_definitions(coralsph_parallel PRIVATE CORALSPH_WITH_MPI)
  target_link_libraries(coralsph_parallel PRIVATE MPI::MPI_C)
endif()

foreach(dimension 2 3)
  set(target coralsph_solver)
  if(dimension EQUAL 3)
    set(target coralsph_solver_3d)
  endif()
  add_library(${target} ${CORALSPH_SOLVER_SOURCES})
  coralsph_compile_settings(${target})
  target_compile_definitions(${target} PUBLIC CORALSPH_DIMENSION=${dimension})
  target_link_libraries(${target} PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX coralsph_parallel)
endforeach()

# The layers above the solver (coral/, output/, config/, setup/, app/), also
# once per dimension from the same sources: coralsph_core (2D) on
# coralsph_solver and coralsph_core_3d on coralsph_solver_3d (the solver's
# CORALSPH_DIMENSION comes with it). The executables coralsph and
# coralsph-3d are the same main.cpp; coralsph runs coralsph-3d, next to it,
# for a case with `dimensions: 3` (src/app/main.cpp).
set(CORALSPH_CORE_SOURCES
  src/coral/food.cpp
  src/setup/particle_builder.cpp
  src/setup/geometry_check.cpp
  src/config/case_config.cpp
  src/config/case_reader.cpp
  src/config/csv_table.cpp
  src/config/height_map.cpp
  src/config/stl_surface.cpp
  src/config/dimensions.cpp
  src/config/read_sections.cpp
  src/config/schema.cpp
  src/config/step_limits.cpp
  src/config/validation.cpp
  src/config/validate_geometry.cpp
  src/output/snapshots.cpp
  src/app/progress.cpp
  src/app/run.cpp
  src/app/run_common.cpp
  src/app/run_outputs.cpp
  src/app/run_processes.cpp
  src/app/run_growth.cpp
  src/app/check.cpp
  src/setup/restart.cpp
  src/coral/collapse.cpp
  src/coral/collapse_settle.cpp
  src/coral/member_grid.cpp
  src/coral/growth.cpp
  src/coral/colony.cpp
  src/coral/flow_phase.cpp
  src/coral/growth_loop.cpp
  src/output/growth_table.cpp
  src/setup/memory_estimate.cpp
  src/output/output_dir.cpp
  src/output/force_table.cpp
  src/setup/initial_flow.cpp
  src/setup/solver_setup.cpp
)
foreach(dimension 2 3)
  set(target coralsph_core)
  set(solver coralsph_solver)
  set(program coralsph)
  if(dimension EQUAL 3)
    set(target coralsph_core_3d)
    set(solver coralsph_solver_3d)
    set(program coralsph-3d)
  endif()
  add_library(${target} ${CORALSPH_CORE_SOURCES})
  coralsph_compile_settings(${target})
  target_include_directories(${target} PUBLIC ${HDF5_INCLUDE_DIRS})
  target_link_libraries(${target} PUBLIC ${solver} ${HDF5_C_LIBRARIES} yaml-cpp)
  if(CORALSPH_COLLECTIVE_HDF5)  # parallel HDF5's header includes mpi.h
    target_compile_definitions(${target} PRIVATE CORALSPH_COLLECTIVE_HDF5)
    target_link_libraries(${target} PUBLIC MPI::MPI_C)
  endif()
  add_executable(${program} src/app/main.cpp)
  target_link_libraries(${program} PRIVATE ${target})
endforeach()

add_executable(coralsph_bench bench/bench.cpp)
target_link_libraries(coralsph_bench PRIVATE coralsph_core)
# The same benchmark in 3D (on the 3D solver alone: the case layers are 2D).
add_executable(coralsph_bench_3d bench/bench.cpp)
target_link_libraries(coralsph_bench_3d PRIVATE coralsph_solver_3d)

if(CORALSPH_TESTS)
  enable_testing()
  find_package(Catch2 REQUIRED)
  include(Catch)
  add_executable(coralsph_tests
    tests/main.cpp
    tests/unit/test_kernel.cpp
    tests/unit/test_neighbours.cpp
    tests/unit/test_domain_slabs.cpp
    tests/unit/test_physics.cpp
    tests/unit/test_wall_walk.cpp
    tests/unit/test_block_reach.cpp
    tests/unit/test_pair_lanes.cpp
    tests/unit/test_density_diffusion.cpp
    tests/unit/test_config.cpp
    tests/unit/test_io.cpp
    tests/validation/test_validation.cpp
    tests/validation/test_open_boundary_order.cpp
    tests/unit/test_growth.cpp
    tests/unit/test_growth_readings.cpp
    tests/unit/test_driving_current.cpp
    tests/integration/test_mach_warning.cpp
    tests/integration/test_growth_run.cpp
    tests/unit/test_collapse.cpp
    tests/integration/test_restart.cpp
    tests/validation/test_cavity.cpp
    tests/unit/test_mutation.cpp
    tests/unit/test_memory.cpp
    tests/unit/test_output_dir.cpp
    tests/unit/test_geometry_check.cpp
    tests/unit/test_case_reader.cpp
    tests/validation/test_bodies.cpp
    tests/validation/test_open_boundaries.cpp
    tests/validation/test_inflow_waves.cpp
    tests/validation/test_bulk_viscosity.cpp
    tests/validation/test_seabed.cpp
    tests/validation/test_food.cpp
    tests/validation/test_energy.cpp
    tests/validation/test_initial_flow.cpp
  )
  target_link_libraries(coralsph_tests PRIVATE coralsph_core Catch2::Catch2)
  target_compile_definitions(coralsph_tests PRIVATE
    CORALSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # tests/unit (one function on hand-built data), tests/integration (whole
  # runs, restarts, the command line), tests/validation (analytical solutions
  # and reference data); the scripts' tests are tests/test_*.py.
  target_include_directories(coralsph_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  # ctest cuts a discovered test name at a ';', and the cut name then matches
  # no Catch2 test: it "passes" without running. Refuse such names.
  file(GLOB_RECURSE _coralsph_test_sources ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  foreach(_source ${_coralsph_test_sources})
    file(STRINGS ${_source} _bad_names REGEX "TEST_CASE\\(\"[^\"]*;")
    if(_bad_names)
      message(FATAL_ERROR "${_source}: a TEST_CASE name contains ';', which ctest cannot run; use a comma")
    endif()
  endforeach()
  # One OpenMP thread per test: ctest -j2 runs two at once on two cores, and
  # oversubscribed OpenMP barriers are slow. The thread-count test sets its own.
  catch_discover_tests(coralsph_tests PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  # The 3D solver's tests (tests/solver_3d/): kernel, neighbour grid, pair
  # terms and flows on hand-built lattices (tests/lattice.hpp, no case file),
  # against the 2D solver where it is comparable (reference_2d.cpp, built in
  # 2D: each solver's names live in their dimension's namespace).
  add_library(coralsph_reference_2d STATIC tests/solver_3d/reference_2d.cpp)
  target_include_directories(coralsph_reference_2d PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(coralsph_reference_2d PRIVATE coralsph_solver)
  add_executable(coralsph_tests_3d
    tests/main.cpp
    tests/solver_3d/test_kernel_3d.cpp
    tests/solver_3d/test_neighbours_3d.cpp
    tests/solver_3d/test_physics_3d.cpp
    tests/unit/test_wall_walk.cpp
    tests/unit/test_block_reach.cpp
    tests/unit/test_pair_lanes.cpp
    tests/solver_3d/test_flows_3d.cpp
    tests/case_3d/test_cases_3d.cpp
    tests/case_3d/test_bodies_3d.cpp
    tests/case_3d/test_food_3d.cpp
    tests/case_3d/test_open_boundaries_3d.cpp
    tests/case_3d/test_seabed_3d.cpp
    tests/case_3d/test_collapse_3d.cpp
  )
  # With the 3D case layers (tests/case_3d/: the shipped 3D cases, 3D walls);
  # they are not in the dimension's namespace, so no 2D case layer joins them.
  target_link_libraries(coralsph_tests_3d PRIVATE coralsph_core_3d coralsph_reference_2d Catch2::Catch2)
  target_compile_definitions(coralsph_tests_3d PRIVATE CORALSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_include_directories(coralsph_tests_3d PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  catch_discover_tests(coralsph_tests_3d PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  add_test(NAME bench_smoke COMMAND coralsph_bench --smoke)
  add_test(NAME bench_smoke_3d COMMAND coralsph_bench --dimensions 3 --smoke)
  set_tests_properties(bench_smoke_3d PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1"
                       PASS_REGULAR_EXPRESSION "3D periodic shear box.*smoke: ok")
  add_test(NAME bench_schemes COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/bench_schemes.sh $<TARGET_FILE:coralsph_bench>)
  add_test(NAME cli_errors COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/cli_errors.sh $<TARGET_FILE:coralsph> ${CMAKE_SOURCE_DIR})
  add_test(NAME output_lock COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/output_lock.sh $<TARGET_FILE:coralsph> ${CMAKE_SOURCE_DIR})
  add_test(NAME memory_guard COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/memory_guard.sh $<TARGET_FILE:coralsph> ${CMAKE_SOURCE_DIR})
  add_test(NAME bad_input COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/bad_input.sh $<TARGET_FILE:coralsph> ${CMAKE_SOURCE_DIR})
  # The scripts' interpreter: PYTHON at configure time or -DCORALSPH_PYTHON
  # (scripts/setup.sh passes the one it found), remembered in the cache so that
  # a later cmake run without it does not switch to a python3 that lacks numpy
  # and h5py. A script test fails with one line when a package is missing.
  if(NOT "$ENV{PYTHON}" STREQUAL "")
    set(CORALSPH_PYTHON "$ENV{PYTHON}" CACHE STRING "Python interpreter of the script tests" FORCE)
  elseif(NOT CORALSPH_PYTHON)
    set(CORALSPH_PYTHON python3 CACHE STRING "Python interpreter of the script tests")
  endif()
  execute_process(COMMAND ${CORALSPH_PYTHON} -c "import numpy, h5py, matplotlib, scipy, yaml"
                  RESULT_VARIABLE _coralsph_python_lacks OUTPUT_QUIET ERROR_QUIET)
  if(_coralsph_python_lacks)
    message(WARNING "coralsph: ${CORALSPH_PYTHON} cannot import numpy, h5py, matplotlib, scipy and yaml, so the "
                    "script tests will fail: configure with -DCORALSPH_PYTHON=/usr/bin/python3 (scripts/setup.sh finds one)")
  endif()
  # A sample of the case fuzzer (scripts/fuzz_cases.py): no crash, hang or refusal that names no key or file.
  add_test(NAME fuzz_cases COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/fuzz_cases.py
           --bin $<TARGET_FILE:coralsph> --sample 30 --seed 7 --timeout 20
           --fail-on crash,hang,refused-unnamed)
  set_tests_properties(fuzz_cases PROPERTIES TIMEOUT 120)
  if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
    add_test(NAME mpi_ranks COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/mpi_ranks.sh $<TARGET_FILE:coralsph>
             ${CMAKE_SOURCE_DIR} ${CORALSPH_PYTHON})
    # Alone: up to 4 ranks on the cores, whose waiting ranks poll; another test beside them slows both five-fold.
    set_tests_properties(mpi_ranks PROPERTIES RUN_SERIAL TRUE TIMEOUT 900 SKIP_RETURN_CODE 77)
    # The cluster recipes on a one-node SLURM started by the test (skipped without slurm-wlm or root).
    add_test(NAME slurm_local COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/slurm_local.sh $<TARGET_FILE:coralsph>
             ${CMAKE_SOURCE_DIR} ${CORALSPH_PYTHON})
    set_tests_properties(slurm_local PROPERTIES RUN_SERIAL TRUE TIMEOUT 900 SKIP_RETURN_CODE 77)
  endif()
  add_test(NAME sweep_script COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_sweep.py
           --binary $<TARGET_FILE:coralsph> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME gravity_figure_script COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_gravity_figure.py
           --binary $<TARGET_FILE:coralsph> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(gravity_figure_script PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  add_test(NAME cavity_ghia_script COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_cavity_ghia.py
           --binary $<TARGET_FILE:coralsph> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_errors output_lock memory_guard bad_input bench_smoke bench_schemes sweep_script cavity_ghia_script
                       PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  # The layers of docs/model.md ("Code layout"), file sizes and function lengths.
  # The docs: links, anchors, file references, every header and script listed, no development history.
  add_test(NAME doc_links COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/check_doc_links.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME code_layout COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/check_layers.py
           --root ${CMAKE_SOURCE_DIR})
  add_test(NAME growth_rules_check_script COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_growth_rules_check.py
           --binary $<TARGET_FILE:coralsph> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(growth_rules_check_script PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  # 3D cases through coralsph (which runs coralsph-3d): Couette against Eq. 16,
  # a tiny colony by the growth rules and its restart, the 3D refusals.
  add_test(NAME three_d_cases COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_3d_cases.py
           --binary $<TARGET_FILE:coralsph> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(three_d_cases PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  # ParaView reads a 3D run's XDMF (Debian's pvpython: python3-paraview;
  # scripts/setup.sh installs it with CORALSPH_PARAVIEW=1, as CI does).
  find_program(CORALSPH_PVPYTHON pvpython)
  if(CORALSPH_PVPYTHON)
    add_test(NAME paraview_xdmf COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_paraview_xdmf.py
             --binary $<TARGET_FILE:coralsph> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(paraview_xdmf PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;CORALSPH_PVPYTHON=${CORALSPH_PVPYTHON}")
  endif()
  add_test(NAME food_study_script COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_food_study.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME growth_study_script COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_growth_study.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME colony_measures_script COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_colony_measures.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME cavity_convergence_script COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_cavity_convergence.py
           --binary $<TARGET_FILE:coralsph> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(cavity_convergence_script PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  add_test(NAME energy_budget_script COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_energy_budget.py
           --binary $<TARGET_FILE:coralsph> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(energy_budget_script PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  add_test(NAME cylinder_script COMMAND ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_cylinder.py
           --binary $<TARGET_FILE:coralsph> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(cylinder_script PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  # A script run by a Python without the packages says which in one line and exits 2.
  add_test(NAME scripts_missing_packages COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/missing_packages.sh
           ${CORALSPH_PYTHON} ${CMAKE_SOURCE_DIR})
endif()

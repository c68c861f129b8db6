find_package(GTest REQUIRED)
include(GoogleTest)

# carbody_add_gtest(<name> LABEL <label> SOURCES <files...> [LIBS <targets...>])
# One executable per module keeps link time low on 2 cores; each TEST() becomes a CTest test.
function(carbody_add_gtest name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main carbody_warnings)
  target_compile_definitions(${name} PRIVATE
    CARBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CARBODY_BINARY="$<TARGET_FILE:carbody>")
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

carbody_add_gtest(test_core LABEL unit
  SOURCES
    unit/mesh/test_mesh.cpp
    unit/elements/test_beam3d.cpp
    unit/elements/test_point_mass_spring.cpp
    unit/elements/test_shell_mitc4.cpp
    unit/elements/test_shell_tri3.cpp
    unit/elements/test_shell_membrane.cpp
    unit/elements/test_shell_obstacle_course.cpp
    unit/elements/test_element_contract.cpp
    unit/elements/test_rod.cpp
    unit/dof/test_dof_map.cpp
    unit/assembly/test_assembler.cpp
    unit/core/test_products.cpp
    unit/core/test_atomic_file.cpp
    unit/post/test_mode_correlation.cpp
    unit/post/test_eigen_sensitivity.cpp
  LIBS carbody::assembly carbody::post)

# Its own main(): the process re-executes itself with its start-up environment first.
carbody_add_gtest(test_startup_environment LABEL unit
  SOURCES unit/core/test_startup_environment.cpp
  LIBS carbody::core)

carbody_add_gtest(test_quality LABEL unit
  SOURCES unit/quality/test_quality.cpp
  LIBS carbody::quality nlohmann_json::nlohmann_json)

carbody_add_gtest(test_solver LABEL unit
  SOURCES
    unit/solver/test_cholmod_shift_invert.cpp
    unit/solver/test_sturm_count.cpp
    unit/solver/test_modal_solver.cpp
    unit/solver/test_slicing.cpp
    unit/solver/test_block_krylov_schur.cpp
    unit/solver/test_modal_request.cpp
  LIBS carbody::solver)

# The output-format registries (core/output_registry.hpp) with the writers of solve.
carbody_add_gtest(test_io LABEL unit
  SOURCES unit/io/test_writer_registry.cpp
  LIBS carbody::pipeline)

# The writers of solve from a hand-built plain result (core/modal_outcome.hpp): io alone.
carbody_add_gtest(test_io_plain LABEL unit
  SOURCES unit/io/test_plain_result.cpp
  LIBS carbody::io nlohmann_json::nlohmann_json)

# libgmsh loaded on first use (io/gmsh_library.hpp): its own program, which calls Gmsh once.
carbody_add_gtest(test_gmsh_library LABEL unit
  SOURCES unit/io/test_gmsh_library.cpp
  LIBS carbody::io)

carbody_add_gtest(test_gmsh_session LABEL regression
  SOURCES regression/test_gmsh_session.cpp
  LIBS carbody::io carbody::core Gmsh::Headers)

carbody_add_gtest(test_pipeline LABEL regression
  SOURCES
    regression/test_model_file.cpp
    regression/test_spring_mass.cpp
    regression/test_beams.cpp
    regression/test_rods.cpp
    regression/test_membranes.cpp
    regression/test_process_memory.cpp
    regression/test_cli.cpp
    regression/test_mode_labels.cpp
    regression/test_vtk_output.cpp
    regression/test_bdf_reader.cpp
    regression/test_bdf_lumped_mass.cpp
    regression/test_inp_reader.cpp
    regression/test_inp_writer.cpp
    regression/test_reduction.cpp
    regression/test_modal_request.cpp
    regression/test_compare.cpp
    regression/test_update.cpp
    regression/test_skew_supports.cpp
  LIBS carbody::pipeline VTK::IOXML nlohmann_json::nlohmann_json)
add_dependencies(test_pipeline carbody)

# The executable outside the repository: --version, bundled data found from another directory.
carbody_add_gtest(test_cli_environment LABEL regression
  SOURCES regression/test_cli_environment.cpp
  LIBS Eigen3::Eigen)
target_compile_definitions(test_cli_environment PRIVATE CARBODY_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(test_cli_environment carbody)

# The parametric ICF coach generator end to end (generate at h = 0.5 m, read back, solve).
carbody_add_gtest(test_coach LABEL regression
  SOURCES regression/test_coach.cpp
  LIBS carbody::pipeline carbody::generators)

carbody_add_gtest(test_dva LABEL unit
  SOURCES unit/dva/test_dva.cpp
  LIBS carbody::dva)

carbody_add_gtest(test_ride LABEL unit
  SOURCES unit/ride/test_ride.cpp
  LIBS carbody::ride)

carbody_add_gtest(test_dva_fe LABEL regression
  SOURCES regression/test_dva_fe.cpp regression/test_ride_fe.cpp
  LIBS carbody::pipeline)

# Hostile inputs through the executable: exit 2 naming file/line/entity, nothing written.
# Every input that ever crashed (fuzz/regressions/) through its reader.
carbody_add_gtest(test_hostile LABEL regression
  SOURCES regression/test_hostile_inputs.cpp regression/test_fuzz_regressions.cpp
  LIBS carbody::pipeline)
add_dependencies(test_hostile carbody)

# The layering of docs/ARCHITECTURE.md: every #include <carbody/...> against the table, and a
# self-test that a planted arrow against it is reported.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture_layering
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME architecture_layering_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layering.py ${PROJECT_SOURCE_DIR} --self-test)
set_tests_properties(architecture_layering architecture_layering_self_test PROPERTIES LABELS unit)

# The distributed backend under MPI (builds with PETSc/SLEPc): one ctest test, the whole binary
# under `mpirun -np 2` (every test is collective); root and 2 shared cores need the two options.
if(CARBODY_HAVE_PETSC)
  add_executable(test_distributed distributed/test_distributed.cpp)
  target_link_libraries(test_distributed PRIVATE carbody::pipeline GTest::gtest carbody_warnings)
  target_compile_definitions(test_distributed PRIVATE CARBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME distributed_np2
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 2
                   $<TARGET_FILE:test_distributed>)
  set_tests_properties(distributed_np2 PROPERTIES LABELS regression TIMEOUT 900
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;OPENBLAS_NUM_THREADS=1")
endif()

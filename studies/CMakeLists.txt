# One folder a job (studies/README.md): the command line, readers and writers, one-run commands,
# the task farm, calibration, diagnosis, tables, benchmarks of the code itself, plot launching.
add_library(interlock_studies
            cli/contact_json.cpp
            config/yaml_check.cpp config/soil_file.cpp config/bed_config.cpp config/wheel_config.cpp
            io/measured.cpp io/results_json.cpp
            run/bed_study.cpp run/wheel_study.cpp run/triaxial_study.cpp
            sweep/farm.cpp sweep/sweep.cpp sweep/wheel_jobs.cpp
            calibrate/calibrate.cpp converge/converge.cpp verdict/verdict.cpp stats/realisations.cpp
            diagnose/diagnose.cpp diagnose/simulate.cpp diagnose/score.cpp diagnose/decide.cpp diagnose/verify.cpp
            diagnose/report.cpp
            table/table.cpp
            bench/scorecard_json.cpp bench/bench_settle.cpp bench/bench_wheel.cpp
            plots/run_plot.cpp)
target_compile_definitions(interlock_studies PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(interlock_studies PUBLIC interlock_contact interlock_integrate interlock_bed interlock_wheel yaml-cpp
                      PRIVATE nlohmann_json::nlohmann_json)

# MPI (OpenMPI) for `mpirun -n K interlock sweep`: optional, the local task farm needs none.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(interlock_studies PRIVATE MPI::MPI_CXX)
  target_compile_definitions(interlock_studies PRIVATE INTERLOCK_HAVE_MPI=1)
  set(INTERLOCK_MPIEXEC ${MPIEXEC_EXECUTABLE} CACHE INTERNAL "")
  # The halo exchange of a spatially decomposed run, measured between ranks (docs/mpi_design.md).
  add_executable(interlock-halo-bench bench/halo_bench.cpp)
  target_link_libraries(interlock-halo-bench PRIVATE interlock_util MPI::MPI_CXX)
else()
  message(STATUS "interlock: no MPI found; sweeps run as local jobs only (install libopenmpi-dev for mpirun)")
endif()

add_executable(interlock cli/main.cpp)
target_link_libraries(interlock PRIVATE interlock_studies CLI11::CLI11)

if(INTERLOCK_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

add_executable(interlock-peer-export peers/wheel/export_liggghts.cpp)
target_link_libraries(interlock-peer-export PRIVATE interlock_studies)

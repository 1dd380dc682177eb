include(GoogleTest)

# interlock_test(NAME LABEL LAYER SOURCES...): a test program linked to the one layer it tests
# (interlock_shapes, _contact, _integrate, _bed, _wheel or _studies) and what that layer needs.
function(interlock_test name label layer)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${layer} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # ctest -j2 runs two test programs at once on 2 cores: OpenMP threads that spin while waiting
  # would then fight each other (measured: a 2-thread bed test 5x slower), so they sleep.
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT OMP_WAIT_POLICY=PASSIVE DISCOVERY_TIMEOUT 60)
endfunction()

interlock_test(test_shapes unit interlock_shapes unit/shapes/test_sphere_trisphere.cpp unit/shapes/test_polyhedron.cpp
               unit/shapes/test_ellipsoid.cpp unit/shapes/test_grain.cpp)
interlock_test(test_contact unit interlock_contact unit/contact/test_pair_table.cpp unit/contact/test_analytic.cpp
               unit/contact/test_mesh.cpp unit/contact/test_laws.cpp unit/contact/test_interaction.cpp
               unit/contact/test_ellipsoid_contact.cpp unit/contact/test_sat_pruned.cpp)
target_compile_definitions(test_contact PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
interlock_test(test_integrate unit interlock_integrate unit/integrate/test_world.cpp unit/integrate/test_rotation.cpp)
interlock_test(test_bed unit interlock_bed unit/bed/test_bed.cpp)
interlock_test(test_triaxial unit interlock_bed unit/bed/test_triaxial.cpp)
interlock_test(test_wheel unit interlock_wheel unit/wheel/test_wong_reece.cpp unit/wheel/test_rig.cpp unit/wheel/test_series_stats.cpp)
# The shipped soil files (wheel/soils/) are read through studies/config/soil_file (yaml-cpp lives
# in studies/), so their tests are studies' tests.
interlock_test(test_studies unit interlock_studies unit/studies/test_measured.cpp unit/studies/test_diagnose.cpp
               unit/studies/test_results_json.cpp unit/studies/test_shipped_soils.cpp
               unit/studies/test_realisations.cpp unit/studies/test_farm.cpp)
target_compile_definitions(test_studies PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
interlock_test(test_narrowphase_validation validation interlock_contact validation/test_narrowphase_scorecard.cpp)
interlock_test(test_chung_ooi validation interlock_integrate validation/test_chung_ooi.cpp)
interlock_test(test_dynamics validation interlock_bed validation/test_dynamics.cpp)
interlock_test(test_triaxial_hertz validation interlock_bed validation/test_triaxial_hertz.cpp)
interlock_test(test_wheel_bed validation interlock_wheel validation/test_wheel_bed.cpp)
interlock_test(test_regression regression interlock_contact regression/test_contact_golden.cpp)
target_compile_definitions(test_regression PRIVATE
  INTERLOCK_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/regression/golden")
interlock_test(test_regression_world regression interlock_integrate regression/test_world_checkpoint.cpp)
target_compile_definitions(test_regression_world PRIVATE
  INTERLOCK_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/regression/golden"
  INTERLOCK_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/regression/fixtures")

# Command-line behaviour: bad input names the pair and the field, and exits non-zero.
set(CLI $<TARGET_FILE:interlock>)
set(FIX ${CMAKE_CURRENT_SOURCE_DIR}/regression/fixtures)
add_test(NAME cli.contact_reports_bad_quaternion COMMAND ${CLI} contact ${FIX}/bad_quaternion.json)
set_tests_properties(cli.contact_reports_bad_quaternion PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME cli.contact_bad_quaternion_message COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DARGS=contact\;${FIX}/bad_quaternion.json
  -DEXPECT=pairs\\[1\\]\\.b\\.orientation.*not\ a\ unit\ quaternion -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
set_tests_properties(cli.contact_bad_quaternion_message PROPERTIES LABELS unit)
add_test(NAME cli.contact_degenerate_vertices_message COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DARGS=contact\;${FIX}/coplanar_vertices.json
  -DEXPECT=pairs\\[0\\]\\.a\\.vertices.*coplanar -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
set_tests_properties(cli.contact_degenerate_vertices_message PROPERTIES LABELS unit)
add_test(NAME cli.contact_unknown_backend COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DARGS=contact\;${FIX}/cubes.json\;--backend\;gjk -DEXPECT=unknown\ --backend -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
set_tests_properties(cli.contact_unknown_backend PROPERTIES LABELS unit)
add_test(NAME cli.sweep_names_a_list_used_as_a_field_name_in_its_overrides COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DARGS=sweep\;${FIX}/sweep_list_as_field_name.yaml
  -DEXPECT=sweep_list_as_field_name.yaml:.field.'variants.0.set.bed.grain.[?]':.a.field.name.must.be.plain.text
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
set_tests_properties(cli.sweep_names_a_list_used_as_a_field_name_in_its_overrides PROPERTIES LABELS unit)
add_test(NAME cli.contact_matches_golden COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DARGS=contact\;${FIX}/cubes.json -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/regression/golden/cubes_contact.json
  -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_json.cmake)
set_tests_properties(cli.contact_matches_golden PROPERTIES LABELS regression)

# interlock table: the classical model end to end, and a bad config leaves earlier output intact.
add_test(NAME cli.table_wong_reece_writes_csv_and_json COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DCONFIG=${PROJECT_SOURCE_DIR}/studies/configs/table_wong_reece.yaml
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/table_case -P ${CMAKE_CURRENT_SOURCE_DIR}/table_case.cmake)
set_tests_properties(cli.table_wong_reece_writes_csv_and_json PROPERTIES LABELS unit)

# plot_sweep.py: classical-model table plus measured data to one PNG; bad measured data is named.
add_test(NAME cli.plot_sweep_makes_png COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DCONFIG=${PROJECT_SOURCE_DIR}/studies/configs/table_wong_reece.yaml
  -DPLOT=${PROJECT_SOURCE_DIR}/studies/plots/plot_sweep.py -DWORK=${CMAKE_CURRENT_BINARY_DIR}/plot_case
  -P ${CMAKE_CURRENT_SOURCE_DIR}/plot_case.cmake)
set_tests_properties(cli.plot_sweep_makes_png PROPERTIES LABELS unit)

# interlock bed / wheel end to end: resume equals an uninterrupted run; bad configs are named.
add_test(NAME cli.wheel_resume_and_bad_configs COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/wheel_case -P ${CMAKE_CURRENT_SOURCE_DIR}/wheel_cli_case.cmake)
set_tests_properties(cli.wheel_resume_and_bad_configs PROPERTIES LABELS regression)

# interlock sweep: local, 2-job and `mpirun -n 2` runs give the same cases; reruns keep finished
# cases; bad sweep configs are named.
add_test(NAME cli.sweep_parallel_mpi_resume_and_bad_configs COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sweep_case -DMPIEXEC=${INTERLOCK_MPIEXEC} -DFIX=${FIX}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli_case.cmake)
set_tests_properties(cli.sweep_parallel_mpi_resume_and_bad_configs PROPERTIES LABELS regression)
# interlock diagnose end to end on a tiny bed: outputs, shared runs, bad input named.
add_test(NAME cli.diagnose_outputs_shared_runs_and_bad_input COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/diagnose_case -P ${CMAKE_CURRENT_SOURCE_DIR}/diagnose_cli_case.cmake)
set_tests_properties(cli.diagnose_outputs_shared_runs_and_bad_input PROPERTIES LABELS regression TIMEOUT 1200)
# The CLI bounds OpenMP's spin-wait (libgomp's default made runs 7-32x slower beside other busy
# processes, as in this suite's own parallel tiers) and leaves a user's setting alone.
find_program(BASH bash REQUIRED)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/omp_wait_case)
add_test(NAME cli.openmp_waits_are_bounded_unless_the_user_sets_them COMMAND ${BASH}
  ${CMAKE_CURRENT_SOURCE_DIR}/omp_wait.sh ${CLI} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/omp_wait_case)
set_tests_properties(cli.openmp_waits_are_bounded_unless_the_user_sets_them PROPERTIES LABELS unit)

# Science tier: hidden effects end to end on simulator-made data (rolling resistance, a size
# distribution no candidate has, none); ~10 min on 2 cores. `ctest -L science` runs it alone.
# Kill tier (label `kill`, ~2.5 min): SIGKILL in the middle of checkpoint, bed and result writes
# (injected), at random times and on one MPI rank; every resumed run must end byte-identical to an
# uninterrupted one; damaged checkpoints are refused; a full disk stops the run cleanly.
add_test(NAME kill.resumed_runs_match_uninterrupted_ones_byte_for_byte COMMAND ${BASH}
  ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh ${CLI} ${CMAKE_CURRENT_BINARY_DIR}/kill_case ${INTERLOCK_MPIEXEC})
set_tests_properties(kill.resumed_runs_match_uninterrupted_ones_byte_for_byte PROPERTIES LABELS kill TIMEOUT 900 COST 5000)
add_test(NAME science.diagnose_names_hidden_effects_end_to_end COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/science_case -P ${CMAKE_CURRENT_SOURCE_DIR}/science_hidden_effects.cmake)
# COST: start it first, so the rest of the suite runs beside it rather than after it.
set_tests_properties(science.diagnose_names_hidden_effects_end_to_end PROPERTIES LABELS science TIMEOUT 2400 COST 10000)

# Fuzz targets (tests/fuzz/): in this build, a replay program runs each target's kept corpus
# (seeds from the shipped examples + every crasher found) as a regression test; with
# -DINTERLOCK_FUZZ=ON (clang) the same targets link libFuzzer (tests/fuzz/run_fuzz.sh).
set(INTERLOCK_FUZZ_TARGETS wheel_config bed_config sweep_config table_config calibrate_config converge_config
    verdict_config diagnose_plan soil measured_csv
    stl_mesh obj_shape xyz_shape stl_shape contact_json bed_file bed_payload checkpoint_payload)
if(INTERLOCK_FUZZ)
  add_executable(interlock-fuzz fuzz/fuzz_targets.cpp)
  target_link_options(interlock-fuzz PRIVATE -fsanitize=fuzzer)
  set(fuzz_exe interlock-fuzz)
else()
  add_executable(interlock-fuzz-replay fuzz/fuzz_targets.cpp fuzz/fuzz_replay.cpp)
  set(fuzz_exe interlock-fuzz-replay)
endif()
target_link_libraries(${fuzz_exe} PRIVATE interlock_studies)
target_include_directories(${fuzz_exe} PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(${fuzz_exe} PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The kept corpus as regression tests: the replay program, or libFuzzer itself with -runs=0
# (every input once, under its sanitizers) in the fuzz build.
foreach(t ${INTERLOCK_FUZZ_TARGETS})
  if(INTERLOCK_FUZZ)
    set(replay ${fuzz_exe} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${t})
  else()
    set(replay ${fuzz_exe} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${t})
  endif()
  add_test(NAME fuzz_corpus.${t}_inputs_give_named_errors_never_crashes COMMAND ${replay})
  set_tests_properties(fuzz_corpus.${t}_inputs_give_named_errors_never_crashes PROPERTIES LABELS regression
    ENVIRONMENT "INTERLOCK_FUZZ_TARGET=${t};OMP_WAIT_POLICY=PASSIVE")
endforeach()

# The lab-data spread sensitivity (studies/calibrate/spread_sensitivity.py): its chi-square
# p-value's size and power on synthetic residuals. Debian's python3 (setup.sh installs it).
add_test(NAME studies.spread_sensitivity_pvalue_has_its_size
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/unit/studies/test_spread_sensitivity.py)
set_tests_properties(studies.spread_sensitivity_pvalue_has_its_size PROPERTIES LABELS unit)
# interlock verdict and converge end to end on a tiny case: realisations by seed and by lane,
# intervals, --report, shared beds, bad configs named (~1 min on 2 cores).
add_test(NAME cli.verdict_converge_realisations_and_bad_configs COMMAND ${CMAKE_COMMAND}
  -DCMD=${CLI} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/verdict_case -DFIX=${FIX} -P ${CMAKE_CURRENT_SOURCE_DIR}/verdict_cli_case.cmake)
set_tests_properties(cli.verdict_converge_realisations_and_bad_configs PROPERTIES LABELS regression TIMEOUT 900)
# Every shipped verdict/converge/sweep config reads and builds its variants (--report: nothing runs).
add_test(NAME cli.shipped_study_configs_read_and_build COMMAND ${CMAKE_COMMAND} -DCMD=${CLI}
  -DCONFIGS=${PROJECT_SOURCE_DIR}/studies/configs -DWORK=${CMAKE_CURRENT_BINARY_DIR}/study_configs_case
  -P ${CMAKE_CURRENT_SOURCE_DIR}/study_configs_case.cmake)
set_tests_properties(cli.shipped_study_configs_read_and_build PROPERTIES LABELS regression TIMEOUT 300)

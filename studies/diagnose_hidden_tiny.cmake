# Hidden-effect study of `interlock diagnose`, end to end on the tiny bed of
# studies/configs/wheel_tiny.yaml (not a CI test: ~18 min on the 2 cores, shared with a 2-job
# sweep when measured; the decision rule itself is tested on known curves in
# tests/unit/studies/test_diagnose.cpp). usage:
#   cmake -DCMD=build/studies/interlock -DWORK=out/diagnose-hidden-tiny -P studies/diagnose_hidden_tiny.cmake
#
# On this bed one run scatters by ~4 N in DP and ~1.6 mm in sinkage when the wheel starts one
# grain size further on, as much as the effects. So everything is averaged over three
# realisations, as a lab repeats a test:
#  - the "measured" data are the mean and sd of three runs of the hidden model, with the wheel
#    started at 0.08, 0.09 and 0.10 m, plus seeded noise (synth-data with three variants:
#    "runs: 3");
#  - the diagnosis runs its baseline and every candidate level three times, at 0.05, 0.06 and
#    0.07 m (replicates and candidate_replicates 3, replicate_by start-x), on the same bed.
# The hidden magnitudes are off the candidates' ladders (rolling resistance 0.2 against 0.1/0.3;
# cohesion 1.3e6 against 5.2e5/2.1e6 J/m^3). Expected: rolling -> rolling-resistance,
# cohesion -> cohesion, none -> none. The angular-grains case needs polyhedral truths and
# candidates (~25 core-min more at 90-180 s per polyhedral case) and is not in this design yet.
# -DCMD=interlock -DWORK=folder
include(${CMAKE_CURRENT_LIST_DIR}/diagnose_common.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
configure_file(${CMAKE_CURRENT_LIST_DIR}/configs/wheel_tiny.yaml ${WORK}/wheel.yaml COPYONLY)  # the shared tiny case
set(variants "")
foreach(v rolling cohesion none)
  if(v STREQUAL rolling)
    set(set_ "grain_contact: {rolling_friction: 0.2}, ")
  elseif(v STREQUAL cohesion)
    set(set_ "grain_contact: {cohesion_Jm3: 1.3e6}, ")
  else()
    set(set_ "")
  endif()
  foreach(r a b c)
    if(r STREQUAL a)
      set(x 0.08)
    elseif(r STREQUAL b)
      set(x 0.09)
    else()
      set(x 0.10)
    endif()
    string(APPEND variants "  - {name: ${v}-${r}, set: {${set_}rig: {start_x_m: ${x}}}}\n")
  endforeach()
endforeach()
file(WRITE ${WORK}/truth.yaml "base: wheel.yaml\nslips: [0.1, 0.7]\nvariants:\n${variants}output: {dir: truth}\n")
file(WRITE ${WORK}/plan.yaml "include_unsteady: true
replicates: 3
replicate_by: start-x
candidate_replicates: 3
triaxial: false
candidates:
  - {name: size-distribution, set: {bed: {grain: {distribution: uniform, spread: 2}}}}
  - {name: rolling-resistance, levels: [{grain_contact: {rolling_friction: 0.1}}, {grain_contact: {rolling_friction: 0.3}}]}
  - {name: cohesion, levels: [{grain_contact: {cohesion_Jm3: 5.2e5}}, {grain_contact: {cohesion_Jm3: 2.1e6}}]}
  - {name: refit, levels: [{grain_contact: {friction: 0.48}}, {grain_contact: {friction: 1.12}}]}
runs_dir: runs
")
execute_process(COMMAND ${CMD} sweep ${WORK}/truth.yaml --jobs 2 RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "truth sweep failed (${rc}): ${o} ${e}")
endif()
file(COPY ${WORK}/truth/beds DESTINATION ${WORK}/runs)
set(seed 1)
set(misses "")
foreach(v rolling cohesion none)
  math(EXPR seed "${seed} + 1")
  synth_and_diagnose(${CMD} ${WORK} ${v} ${seed} --variant ${v}-a --variant ${v}-b --variant ${v}-c
    --dp-sd-N 0.5 --sinkage-sd-mm 0.3 --source "hidden-effect study")
  set(cause "${DIAG_CAUSE}")
  message(STATUS "hidden ${v}: ${DIAG_VERDICT}; report ${WORK}/diag-${v}/diagnosis.md")
  if(v STREQUAL rolling)
    set(want rolling-resistance)
  else()
    set(want ${v})
  endif()
  if(NOT cause STREQUAL want)
    string(APPEND misses "hidden ${v}: named '${cause}', expected '${want}'\n")
  endif()
endforeach()
if(misses)
  message(FATAL_ERROR "${misses}")
endif()

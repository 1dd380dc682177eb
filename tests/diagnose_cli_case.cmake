# interlock diagnose end to end on a tiny seeded bed: data synthesized from a model with rolling
# resistance and from the baseline's own model, each diagnosed against a tri-sphere baseline
# with three grain-contact candidates (polyhedral and size-distribution candidates need beds of
# their own; tests/science_hidden_effects.cmake checks the physics end to end). Checks the mechanics, not the
# physics (at this scale one run scatters by ~2.6 N and ~1.8 mm, as much as the effects; the
# decision rule is tested on known curves in tests/unit/studies/test_diagnose.cpp):
#  - diagnosis.json has the documented fields; the report and plot are written;
#  - candidates run as two realisations, like the baseline (their mean is scored);
#  - the second diagnosis, sharing the runs folder, runs no case again;
#  - bad input (measured data, plan) is named with the file and the field, exit != 0.
# -DCMD=interlock -DWORK=folder
include(${CMAKE_CURRENT_LIST_DIR}/../studies/diagnose/diagnose_common.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
configure_file(${CMAKE_CURRENT_LIST_DIR}/../studies/configs/wheel_tiny.yaml ${WORK}/wheel.yaml COPYONLY)  # the shared tiny case
file(WRITE ${WORK}/truth.yaml "base: wheel.yaml
slips: [0.1, 0.7]
variants:
  - {name: rolling, set: {grain_contact: {rolling_friction: 0.2}}}
  - {name: none, set: {rig: {start_x_m: 0.07}}}
output: {dir: truth}
")
file(WRITE ${WORK}/plan.yaml "replicates: 2
replicate_by: start-x
candidate_replicates: 2
candidates_if_fits: true   # the candidates' mechanics are checked whatever the verdict
include_unsteady: true     # tiny drives are not steady; the mechanics are checked, not the physics
triaxial: false
candidates:
  - {name: rolling-resistance, levels: [{grain_contact: {rolling_friction: 0.3}}]}
  - {name: cohesion, levels: [{grain_contact: {cohesion_Jm3: 2.0e6}}]}
  - {name: refit, levels: [{grain_contact: {friction: 0.5}}]}
runs_dir: runs
")
execute_process(COMMAND ${CMD} sweep ${WORK}/truth.yaml --jobs 2 RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "truth sweep failed (${rc}): ${o} ${e}")
endif()
# The diagnoses reuse the truth sweep's bed (same spec): copied, not prepared again.
file(COPY ${WORK}/truth/beds DESTINATION ${WORK}/runs)
set(seed 1)
foreach(v rolling none)
  math(EXPR seed "${seed} + 1")
  synth_and_diagnose(${CMD} ${WORK} ${v} ${seed} --variant ${v} --dp-sd-N 1.0 --sinkage-sd-mm 0.5 --source "diagnose test")
  foreach(f diagnosis.json diagnosis.md diagnosis.png)
    if(NOT EXISTS ${WORK}/diag-${v}/${f})
      message(FATAL_ERROR "diagnose ${v}: missing ${f}")
    endif()
  endforeach()
  set(J "${DIAG_JSON}")
  foreach(path "baseline;rmse_dp_N" "baseline;rmse_sinkage_m" "baseline;by_regime;low;rmse_dp_N"
          "baseline;by_regime;high;rmse_sinkage_m" "candidates;0;name" "candidates;0;rmse_dp_N" "candidates;0;gain"
          "candidates;2;rmse_sinkage_m" "cause" "evidence;0;finding" "cost;cases_run_now")
    string(JSON val ERROR_VARIABLE err GET "${J}" ${path})
    if(err)
      message(FATAL_ERROR "diagnose ${v}: diagnosis.json lacks ${path}: ${err}")
    endif()
  endforeach()
  string(JSON fresh GET "${J}" cost cases_run_now)
  message(STATUS "data with ${v}: ${DIAG_VERDICT} (${fresh} cases run)")
  # Candidate realisations: the wheel started where the baseline's second realisation starts.
  if(NOT EXISTS ${WORK}/runs/refit-r2/slip_+0.700_w10.00/summary.json)
    message(FATAL_ERROR "diagnose ${v}: the second realisation of the refit candidate was not run")
  endif()
  if(v STREQUAL "none" AND NOT fresh EQUAL 0)
    message(FATAL_ERROR "the second diagnosis ran ${fresh} cases again instead of reusing the shared runs folder")
  endif()
endforeach()

function(expect_diag_error name args pattern)
  execute_process(COMMAND ${CMD} diagnose ${args} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${name}: error not named as '${pattern}' (${rc}): ${err}")
  endif()
endfunction()
file(WRITE ${WORK}/bad.csv "# wheel: w\n# load_N: 20\n# soil: s\n# source: t\nslip,dp_N,dp_sd_N,sinkage_mm\n0.1,1,1,2\n")
expect_diag_error(bad_data "${WORK}/bad.csv;--baseline;${WORK}/wheel.yaml" "bad.csv.*sinkage_sd")
file(WRITE ${WORK}/bad_plan.yaml "replicate_by: everything\n")
expect_diag_error(bad_plan "${WORK}/none.csv;--baseline;${WORK}/wheel.yaml;--plan;${WORK}/bad_plan.yaml"
  "bad_plan.yaml: field 'replicate_by'.*bed-seed or start-x")

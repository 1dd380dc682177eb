# SPDX-License-Identifier: GPL-3.0-or-later
# ctest label `science`: `interlock diagnose` end to end on data the simulator made with a known
# hidden effect (issue #17, item 8), on the tiny bed of studies/configs/wheel_tiny.yaml.
#   - rolling: rolling resistance mu_r 0.3, a family the candidates include (ladder 0.15 / 0.45)
#     -> rolling-resistance must be named: as the cause, or as one of the two an "ambiguous"
#     verdict names (cohesion, the other candidate, also lifts the wheel; when the data cannot
#     tell them apart the diagnosis must say so and name the measurement that would, not pick one);
#   - sizes: a broader size distribution (uniform, d_max/d_min 2), which no candidate offers
#     -> the verdict must be "unexplained" (or "insufficient evidence": no cause named);
#   - none: the baseline model itself -> "no systematic discrepancy".
# The "measured" data are like a lab's repeats: four runs of the hidden model, each on a fresh
# bed (seeds 101-104, never a bed the diagnosis runs on), plus seeded noise (0.5 N, 0.3 mm), at
# slips 0.1, 0.4 and 0.7; a row is their mean with their sd (`runs: 4`). The diagnosis runs its
# baseline and every candidate level as four realisations on beds of seeds 3-6 (replicate_by
# bed-seed), so truth and candidates never share a bed. The tiny drive is not steady
# (include_unsteady: true). A first design (three runs at two slips, mu_r 0.2) had too little
# power: its rolling data came out "no systematic discrepancy" (p = 0.055 once the variances
# estimated from three runs were redrawn; 2e-4 if they had been known).
# usage: cmake -DCMD=interlock -DWORK=folder -P tests/science_hidden_effects.cmake
cmake_minimum_required(VERSION 3.18)  # script mode: IN_LIST and string(JSON)
include(${CMAKE_CURRENT_LIST_DIR}/../studies/diagnose/diagnose_common.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
configure_file(${CMAKE_CURRENT_LIST_DIR}/../studies/configs/wheel_tiny.yaml ${WORK}/wheel.yaml COPYONLY)
set(variants "")
foreach(v rolling sizes none)
  if(v STREQUAL rolling)
    set(set_ "grain_contact: {rolling_friction: 0.3}, ")
    set(grain_ "")
  elseif(v STREQUAL sizes)
    set(set_ "")
    set(grain_ "grain: {distribution: uniform, spread: 2}, ")
  else()
    set(set_ "")
    set(grain_ "")
  endif()
  foreach(seed 101 102 103 104)
    string(APPEND variants "  - {name: ${v}-${seed}, set: {${set_}bed: {${grain_}bed: {seed: ${seed}}}}}\n")
  endforeach()
endforeach()
file(WRITE ${WORK}/truth.yaml "base: wheel.yaml\nslips: [0.1, 0.4, 0.7]\nvariants:\n${variants}output: {dir: truth}\n")
file(WRITE ${WORK}/plan.yaml "include_unsteady: true
fit_slips: [0.1, 0.4]
replicates: 4
replicate_by: bed-seed
candidate_replicates: 4
triaxial: false
candidates:
  - {name: rolling-resistance, levels: [{grain_contact: {rolling_friction: 0.15}}, {grain_contact: {rolling_friction: 0.45}}]}
  - {name: cohesion, levels: [{grain_contact: {cohesion_Jm3: 5.2e5}}, {grain_contact: {cohesion_Jm3: 2.1e6}}]}
runs_dir: runs
")
string(TIMESTAMP t0 "%s")
execute_process(COMMAND ${CMD} sweep ${WORK}/truth.yaml --jobs 2 RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "truth sweep failed (${rc}): ${o} ${e}")
endif()
set(seed 1)
set(misses "")
set(table "| hidden | verdict | cause | AIC gains | selection null (95 %) |\n|---|---|---|---|---|\n")
foreach(v rolling sizes none)
  math(EXPR seed "${seed} + 1")
  synth_and_diagnose(${CMD} ${WORK} ${v} ${seed} --variant ${v}-101 --variant ${v}-102 --variant ${v}-103 --variant ${v}-104
    --dp-sd-N 0.5 --sinkage-sd-mm 0.3 --source "science tier: hidden ${v}")
  message(STATUS "hidden ${v}: ${DIAG_VERDICT}; report ${WORK}/diag-${v}/diagnosis.md")
  string(JSON q95 ERROR_VARIABLE err GET "${DIAG_JSON}" thresholds null_best_gain_q95)
  set(gain "")
  string(JSON nc LENGTH "${DIAG_JSON}" candidates)
  math(EXPR last "${nc} - 1")
  foreach(k RANGE ${last})
    string(JSON name GET "${DIAG_JSON}" candidates ${k} name)
    string(JSON g ERROR_VARIABLE err GET "${DIAG_JSON}" candidates ${k} aic_gain)
    if(NOT err)
      string(APPEND gain "${name} ${g}; ")
    endif()
  endforeach()
  string(APPEND table "| ${v} | ${DIAG_VERDICT} | ${DIAG_CAUSE} | ${gain} | ${q95} |\n")
  set(causes "${DIAG_CAUSE}")
  if(DIAG_CAUSE STREQUAL "ambiguous")
    string(JSON c0 GET "${DIAG_JSON}" causes 0)
    string(JSON c1 GET "${DIAG_JSON}" causes 1)
    set(causes "${c0};${c1}")
  endif()
  if(v STREQUAL rolling AND NOT "rolling-resistance" IN_LIST causes)
    string(APPEND misses "hidden rolling: named '${DIAG_CAUSE}' (${DIAG_VERDICT}), expected rolling-resistance\n")
  elseif(v STREQUAL sizes AND NOT DIAG_CAUSE STREQUAL "none")
    string(APPEND misses "hidden sizes (no candidate has it): named '${DIAG_CAUSE}' (${DIAG_VERDICT}), expected none named\n")
  elseif(v STREQUAL sizes AND NOT DIAG_VERDICT MATCHES "^(unexplained|insufficient evidence)")
    string(APPEND misses "hidden sizes: verdict '${DIAG_VERDICT}', expected unexplained (the misfit should be systematic)\n")
  elseif(v STREQUAL none AND NOT DIAG_VERDICT MATCHES "^no systematic discrepancy")
    string(APPEND misses "no hidden effect: verdict '${DIAG_VERDICT}', expected no systematic discrepancy\n")
  endif()
endforeach()
string(TIMESTAMP t1 "%s")
math(EXPR wall "${t1} - ${t0}")
file(WRITE ${WORK}/science.md "# Hidden effects end to end (ctest -L science), ${wall} s\n\n${table}")
message(STATUS "science tier in ${wall} s:\n${table}")
if(misses)
  message(FATAL_ERROR "${misses}")
endif()

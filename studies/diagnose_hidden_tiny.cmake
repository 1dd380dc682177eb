# Hidden-effect study of `interlock diagnose`, end to end on tiny seeded beds (not a CI test:
# at this scale the run-to-run scatter is as large as the effects, see the README's Diagnosis
# section for the measured outcome; the decision rule itself is tested in
# tests/unit/studies/test_diagnose.cpp). usage:
#   cmake -DCMD=build/studies/interlock -DWORK=out/diagnose-hidden-tiny -P studies/diagnose_hidden_tiny.cmake
#
# "Measured" data come from a model that carries a hidden effect, plus seeded Gaussian noise;
# the diagnosis gets only that CSV and a tri-sphere baseline without the effect, and the same
# default candidates every time. It should name:
#   angular grains hidden (polyhedra)             -> polyhedral-grains
#   rolling resistance hidden (mu_r 0.2)          -> rolling-resistance (its ladder: 0.1, 0.3)
#   cohesion hidden (1.3e6 J/m^3 = 0.01 E)        -> cohesion (its ladder: 0.004 E, 0.016 E)
#   nothing hidden (the baseline's model)         -> none
# and, where a cause is named, a gain above its bootstrap sd (diagnose itself requires twice).
# The soil: one layer of 10 mm tri-spheres under a 50 mm wheel at 20 N, driven fast (10 rad/s)
# so that it travels 1.5-4.5 grain sizes in 0.1 s. A bed this coarse scatters from run to run
# (DP by 1-5 N, sinkage by 1-2 mm when the wheel starts one grain size further on), and bed
# seeds differ by more than that, so the data are run on the diagnosis' own soil realisation
# (bed seed 3, wheel start 0.05 m; the hidden magnitudes are off the candidates' ladders and the
# polyhedra run at the bed's step, the candidate at half of it, so no candidate reproduces the
# data exactly), and the no-effect data on an independent one (the wheel two grain sizes on,
# where the diagnosis' realisations are at +0 and +1: replicate_by start-x). The four diagnoses
# share one runs folder, so the baseline and candidate cases run once.
# -DCMD=interlock -DWORK=folder
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
configure_file(${CMAKE_CURRENT_LIST_DIR}/configs/wheel_tiny.yaml ${WORK}/wheel.yaml COPYONLY)  # the shared tiny case
file(WRITE ${WORK}/truth.yaml "base: wheel.yaml
slips: [0.1, 0.7]
variants:
  - {name: angular, set: {bed: {grain: {shape: polyhedron}}}}
  - {name: rolling, set: {grain_contact: {rolling_friction: 0.2}}}
  - {name: cohesion, set: {grain_contact: {cohesion_Jm3: 1.3e6}}}
  - {name: none, set: {rig: {start_x_m: 0.07}}}
output: {dir: truth}
")
file(WRITE ${WORK}/plan.yaml "replicates: 2
replicate_by: start-x
triaxial: false
runs_dir: runs
")
execute_process(COMMAND ${CMD} sweep ${WORK}/truth.yaml --jobs 2 RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "truth sweep failed (${rc}): ${o} ${e}")
endif()

set(expect_angular polyhedral-grains)
set(expect_rolling rolling-resistance)
set(expect_cohesion cohesion)
set(expect_none none)
set(seed 1)
set(failures "")
foreach(v angular rolling cohesion none)
  math(EXPR seed "${seed} + 1")
  execute_process(COMMAND ${CMD} synth-data ${WORK}/truth --variant ${v} --dp-sd-N 1.0 --sinkage-sd-mm 0.5 --seed ${seed}
    --source "hidden-effect test" --out ${WORK}/${v}.csv RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "synth-data ${v} failed (${rc}): ${o} ${e}")
  endif()
  execute_process(COMMAND ${CMD} diagnose ${WORK}/${v}.csv --baseline ${WORK}/wheel.yaml --plan ${WORK}/plan.yaml
    --out ${WORK}/diag-${v} --jobs 2 RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "diagnose ${v} failed (${rc}): ${o} ${e}")
  endif()
  foreach(f diagnosis.json diagnosis.md diagnosis.png)
    if(NOT EXISTS ${WORK}/diag-${v}/${f})
      message(FATAL_ERROR "diagnose ${v}: missing ${f}")
    endif()
  endforeach()
  file(READ ${WORK}/diag-${v}/diagnosis.json J)
  string(JSON cause GET "${J}" cause)
  string(JSON verdict GET "${J}" verdict)
  message(STATUS "hidden ${v}: cause ${cause} (${verdict})")
  if(NOT cause STREQUAL expect_${v})
    string(APPEND failures "hidden ${v}: named '${cause}', expected '${expect_${v}}' (${verdict}); see ${WORK}/diag-${v}/diagnosis.md\n")
    continue()
  endif()
  if(NOT cause STREQUAL "none")
    string(JSON nc LENGTH "${J}" candidates)
    math(EXPR last "${nc} - 1")
    foreach(i RANGE ${last})
      string(JSON name GET "${J}" candidates ${i} name)
      if(name STREQUAL cause)
        string(JSON gain GET "${J}" candidates ${i} gain)
        string(JSON gain_sd GET "${J}" candidates ${i} gain_sd)
        # if() compares real numbers; twice the sd is checked by diagnose itself (a warranted gain).
        if(gain LESS_EQUAL 0 OR gain LESS_EQUAL gain_sd)
          string(APPEND failures "hidden ${v}: gain ${gain} +- ${gain_sd} is not real\n")
        endif()
      endif()
    endforeach()
  endif()
endforeach()
if(failures)
  message(FATAL_ERROR "${failures}")
endif()

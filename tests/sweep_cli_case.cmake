# interlock sweep end to end on a tiny case: two variants sharing one bed, two slips each.
#  - a local serial run, a run under `mpirun -n 2` and a 2-job local run give byte-identical
#    case series (which worker ran a case changes nothing);
#  - a rerun keeps finished cases and runs only the missing one;
#  - bad sweep configs name the file, the variant and the field.
# -DCMD=interlock -DWORK=folder -DFIX=tests/regression/fixtures [-DMPIEXEC=mpirun]
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
configure_file(${FIX}/tiny_sphere_wheel.yaml ${WORK}/wheel.yaml COPYONLY)
file(WRITE ${WORK}/sweep.yaml "base: wheel.yaml
slips: [0.1, 0.5]
variants:
  - {name: mu0.3, set: {grain_contact: {friction: 0.3}}}
  - {name: mu0.8, set: {grain_contact: {friction: 0.8}}}
")
set(CASES mu0.3/slip_+0.100_w2.00 mu0.3/slip_+0.500_w2.00 mu0.8/slip_+0.100_w2.00 mu0.8/slip_+0.500_w2.00)

# run_sweep(OUT [LAUNCH launcher...] [ARGS extra...])
function(run_sweep out)
  cmake_parse_arguments(R "" "" "LAUNCH;ARGS" ${ARGN})
  execute_process(COMMAND ${R_LAUNCH} ${CMD} sweep ${WORK}/sweep.yaml --out ${WORK}/${out} ${R_ARGS}
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "sweep into ${out} failed (${rc}): ${o} ${e}")
  endif()
  set(SWEEP_ERR "${e}" PARENT_SCOPE)
endfunction()
function(same_series a b)
  foreach(c ${CASES})
    file(READ ${WORK}/${a}/${c}/series.csv A)
    file(READ ${WORK}/${b}/${c}/series.csv B)
    if(NOT A STREQUAL B OR A STREQUAL "")
      message(FATAL_ERROR "${c}: series.csv of ${b} differs from ${a}")
    endif()
  endforeach()
endfunction()

run_sweep(serial)
file(GLOB beds LIST_DIRECTORIES true ${WORK}/serial/beds/*)
list(LENGTH beds nbeds)
if(NOT nbeds EQUAL 1)
  message(FATAL_ERROR "two variants with one bed spec should share one bed; found ${nbeds}: ${beds}")
endif()
foreach(f sweep.csv sweep.json report.md mu0.3/sweep.json mu0.8/sweep.json)
  if(NOT EXISTS ${WORK}/serial/${f})
    message(FATAL_ERROR "missing sweep output ${f}")
  endif()
endforeach()
file(STRINGS ${WORK}/serial/sweep.csv rows REGEX "^mu0")
list(LENGTH rows nrows)
if(NOT nrows EQUAL 4)
  message(FATAL_ERROR "sweep.csv should have 4 case rows, has ${nrows}")
endif()
# The friction override reaches the run: the two frictions give different drawbar pulls.
file(READ ${WORK}/serial/mu0.3/slip_+0.500_w2.00/summary.json S3)
file(READ ${WORK}/serial/mu0.8/slip_+0.500_w2.00/summary.json S8)
string(REGEX MATCH "\"dp_N\": [^,]*" D3 "${S3}")
string(REGEX MATCH "\"dp_N\": [^,]*" D8 "${S8}")
if(D3 STREQUAL D8)
  message(FATAL_ERROR "friction 0.3 and 0.8 gave the same DP (${D3}): the grain_contact override did not act")
endif()

# The other runs start from the serial run's bed (same spec: reused, not prepared again).
foreach(d mpi jobs)
  file(COPY ${WORK}/serial/beds DESTINATION ${WORK}/${d})
endforeach()
if(MPIEXEC)
  set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
  set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
  run_sweep(mpi LAUNCH ${MPIEXEC} -n 2 --oversubscribe)
  if(NOT SWEEP_ERR MATCHES "MPI, 2 ranks")
    message(FATAL_ERROR "mpirun -n 2 did not run as a 2-rank MPI farm: ${SWEEP_ERR}")
  endif()
  same_series(serial mpi)
endif()

run_sweep(jobs ARGS --jobs 2)
same_series(serial jobs)
# Resume: remove one finished case; a rerun keeps the other three and redoes that one.
file(REMOVE_RECURSE ${WORK}/jobs/mu0.8/slip_+0.100_w2.00)
run_sweep(jobs ARGS --jobs 2)
string(REGEX MATCHALL "finished earlier" kept "${SWEEP_ERR}")
list(LENGTH kept nkept)
if(NOT nkept EQUAL 3)
  message(FATAL_ERROR "the rerun should keep 3 finished cases, kept ${nkept}: ${SWEEP_ERR}")
endif()
same_series(serial jobs)
# A variant folder belongs to its config: the same name with another friction is refused, not
# answered with the old cases.
file(READ ${WORK}/sweep.yaml SW)
string(REPLACE "friction: 0.8" "friction: 0.7" SW2 "${SW}")
file(WRITE ${WORK}/sweep_changed.yaml "${SW2}")
execute_process(COMMAND ${CMD} sweep ${WORK}/sweep_changed.yaml --out ${WORK}/jobs RESULT_VARIABLE rc ERROR_VARIABLE e)
if(rc EQUAL 0 OR NOT e MATCHES "variant 'mu0.8'.*holds cases of another config")
  message(FATAL_ERROR "a changed variant config reused the old cases or was not named (${rc}): ${e}")
endif()

# Calibration recovers a known friction from data it did not make: the "measured" data are the
# mu = 0.8 model on a bed of another seed (4; the grid runs on seed 3's bed, copied and reused)
# plus seeded noise, and the grid's best fit must be friction 0.8, not 0.3.
file(WRITE ${WORK}/truth_sweep.yaml "base: wheel.yaml
slips: [0.1, 0.5]
variants:
  - {name: truth, set: {grain_contact: {friction: 0.8}, bed: {bed: {seed: 4}}}}
output: {dir: truth}
")
execute_process(COMMAND ${CMD} sweep ${WORK}/truth_sweep.yaml RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "truth sweep on bed seed 4 failed (${rc}): ${o} ${e}")
endif()
execute_process(COMMAND ${CMD} synth-data ${WORK}/truth --variant truth --dp-sd-N 0.5 --sinkage-sd-mm 0.3 --seed 7
  --out ${WORK}/synth.csv RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/synth.csv)
  message(FATAL_ERROR "synth-data failed (${rc}): ${o} ${e}")
endif()
file(WRITE ${WORK}/calib.yaml "base: wheel.yaml
measured: synth.csv
fit_slips: [0.1, 0.5]
packings: [0.62]
frictions: [0.3, 0.8]
include_unsteady: true   # 0.07 s drives: the mechanics are checked, not a steady response
output: {dir: calib}
")
file(COPY ${WORK}/serial/beds DESTINATION ${WORK}/calib)
execute_process(COMMAND ${CMD} calibrate ${WORK}/calib.yaml RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "calibrate failed (${rc}): ${o} ${e}")
endif()
if(NOT o MATCHES "Best fit: packing 0.620, friction 0.80")
  message(FATAL_ERROR "calibration did not recover friction 0.8: ${o}")
endif()
if(NOT e MATCHES "reusing the bed")
  message(FATAL_ERROR "calibration prepared its bed again instead of reusing the copied one: ${e}")
endif()
foreach(f calibration.csv calibration.json calibration.md)
  if(NOT EXISTS ${WORK}/calib/${f})
    message(FATAL_ERROR "missing calibration output ${f}")
  endif()
endforeach()

function(expect_sweep_error name text pattern)
  file(WRITE ${WORK}/${name}.yaml "${text}")
  execute_process(COMMAND ${CMD} sweep ${WORK}/${name}.yaml RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${name}: error not named as '${pattern}': ${err}")
  endif()
endfunction()
expect_sweep_error(bad1 "base: wheel.yaml\nvariants:\n  - {name: a}\n  - {name: a}\n" "bad1.yaml: field 'variants.1.name'.*unique")
expect_sweep_error(bad2 "base: wheel.yaml\nvariants:\n  - {name: a, set: {rig: {slipz: [0.2]}}}\n" "bad2.yaml \\(variant 'a' over .*wheel.yaml\\).*slipz")
expect_sweep_error(bad3 "base: no_such.yaml\n" "bad3.yaml: field 'base'.*cannot open")
expect_sweep_error(bad4 "base: wheel.yaml\nslips: [0.2, 1.4]\n" "bad4.yaml: field 'slips.1.': value 1.4")
file(WRITE ${WORK}/bad.csv "# wheel: w\n# load_N: 20\n# soil: s\n# source: t\nslip,dp_N,dp_sd_N,sinkage_m\n0.1,1,1,0.01\n")
file(WRITE ${WORK}/bad5.yaml "base: wheel.yaml\nmeasured: bad.csv\npackings: [0.6]\nfrictions: [0.5]\n")
execute_process(COMMAND ${CMD} calibrate ${WORK}/bad5.yaml RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "bad.csv: line 5: sinkage needs both its value column sinkage_m .or sinkage_mm. and its spread")
  message(FATAL_ERROR "bad measured data not named: ${err}")
endif()

# interlock verdict and interlock converge end to end on a tiny case (spheres, 20 N wheel, one
# slip, 0.04 s drive):
#  - verdict: two columns of two realisations (bed seeds) and a lanes column of two lanes on one
#    wider bed; each column's point has n = 2 measured between realisations; the pair's interval
#    holds its difference; a --report rerun runs nothing and writes the same verdict.csv;
#  - converge: one factor (time_step x 0.5), two realisations sharing the baseline's beds;
#  - bad configs name the file, the field and the fix.
# -DCMD=interlock -DWORK=folder -DFIX=tests/regression/fixtures
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
configure_file(${FIX}/tiny_sphere_wheel.yaml ${WORK}/wheel.yaml COPYONLY)
file(WRITE ${WORK}/verdict.yaml "base: wheel.yaml
slips: [0.3]
realisations: 2
columns:
  - {name: rough, set: {grain_contact: {friction: 0.8}}}
  - {name: smooth, set: {grain_contact: {friction: 0.1}}}
  - {name: lanes, set: {bed: {bed: {width_m: 0.2}}}, lanes: [0.05, 0.15]}
compare: [[rough, smooth], [lanes, rough]]
output: {dir: out}
jobs: 2
threads: 1
")
execute_process(COMMAND ${CMD} verdict ${WORK}/verdict.yaml RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "verdict failed (${rc}): ${o} ${e}")
endif()
file(READ ${WORK}/out/verdict.json J)
foreach(k 0 1 2)
  string(JSON n GET "${J}" columns ${k} points 0 dp_N n)
  string(JSON between GET "${J}" columns ${k} points 0 dp_N between)
  if(NOT n EQUAL 2 OR NOT between)
    message(FATAL_ERROR "column ${k}: n = ${n}, between = ${between}; expected 2 realisations measured between them")
  endif()
endforeach()
string(JSON d GET "${J}" pairs 0 points 0 dp_N d)
string(JSON lo GET "${J}" pairs 0 points 0 dp_N lo)
string(JSON hi GET "${J}" pairs 0 points 0 dp_N hi)
if(lo GREATER d OR hi LESS d)
  message(FATAL_ERROR "the interval [${lo}, ${hi}] does not hold its difference ${d}")
endif()
string(JSON sentence GET "${J}" pairs 0 sentence)
if(NOT sentence MATCHES "^rough - smooth, DP at slips <= 0.3: ")
  message(FATAL_ERROR "unexpected verdict sentence: ${sentence}")
endif()
foreach(f verdict.csv differences.csv verdict.md)
  if(NOT EXISTS ${WORK}/out/${f})
    message(FATAL_ERROR "verdict wrote no ${f}")
  endif()
endforeach()
if(NOT EXISTS ${WORK}/out/lanes-l1/slip_+0.300_w2.00/summary.json OR NOT EXISTS ${WORK}/out/lanes-l2/slip_+0.300_w2.00/summary.json)
  message(FATAL_ERROR "the lanes column's cases are missing")
endif()
file(GLOB lane_beds ${WORK}/out/beds/tiny-*)
list(LENGTH lane_beds nbeds)
if(NOT nbeds EQUAL 3)  # seeds 3 and 4 (shared by rough and smooth) and the lanes' one wide bed
  message(FATAL_ERROR "expected 3 beds, found ${nbeds}: ${lane_beds}")
endif()
file(READ ${WORK}/out/verdict.csv before)
execute_process(COMMAND ${CMD} verdict ${WORK}/verdict.yaml --report RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
file(READ ${WORK}/out/verdict.csv after)
if(NOT rc EQUAL 0 OR NOT before STREQUAL after OR e MATCHES "bed ready")
  message(FATAL_ERROR "--report changed the results or ran something (${rc}): ${e}")
endif()

file(WRITE ${WORK}/converge.yaml "base: wheel.yaml
slips: [0.3]
realisations: 2
factors: {time_step: [0.5]}
output: {dir: conv}
jobs: 2
threads: 1
")
execute_process(COMMAND ${CMD} converge ${WORK}/converge.yaml RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "converge failed (${rc}): ${o} ${e}")
endif()
file(READ ${WORK}/conv/converge.json C)
string(JSON lv GET "${C}" rows 1 level)
string(JSON pass GET "${C}" rows 1 ddp_N pass)
string(JSON allowed GET "${C}" rows 1 ddp_N allowed)
string(JSON factor GET "${C}" factors time_step)
if(NOT lv STREQUAL "time_step-x0.5" OR allowed LESS_EQUAL 0)
  message(FATAL_ERROR "converge row 1: level ${lv}, allowed ${allowed}")
endif()
file(GLOB conv_beds ${WORK}/conv/beds/tiny-*)
list(LENGTH conv_beds nbeds)
if(NOT nbeds EQUAL 2)  # the step does not change the bed: two seeds, two beds
  message(FATAL_ERROR "expected 2 beds for converge, found ${nbeds}")
endif()

# Bad configs: the file, the field and the fix.
function(expect_error cmd cfg body want)
  file(WRITE ${WORK}/bad.yaml "${body}")
  execute_process(COMMAND ${CMD} ${cmd} ${WORK}/bad.yaml RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(rc EQUAL 0 OR NOT e MATCHES "bad.yaml" OR NOT e MATCHES "${want}")
    message(FATAL_ERROR "${cmd} with ${body}: rc ${rc}, expected an error naming bad.yaml and '${want}', got: ${e}")
  endif()
endfunction()
expect_error(converge bad "base: wheel.yaml\nfactors: {bed_size: [2]}\n" "unknown factor 'bed_size'")
expect_error(converge bad "base: wheel.yaml\nfactors: {time_step: [1]}\n" "is the baseline itself")
expect_error(converge bad "base: wheel.yaml\n" "list the factors to vary")
expect_error(verdict bad "base: wheel.yaml\ncolumns: [{name: a}, {name: a}]\n" "names two columns")
expect_error(verdict bad "base: wheel.yaml\ncolumns: [{name: a}, {name: b, lanes: [0.5]}]\n" "at least two lanes")

# interlock bed + interlock wheel end to end on a tiny case: an interrupted and resumed run
# equals an uninterrupted one byte for byte, and bad configs are named.
# -DCMD=interlock -DWORK=folder
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/bed.yaml "preset: quick
bed: {name: tiny, length_m: 0.24, width_m: 0.1, depth_m: 0.03, layers: 1, closed_loop: false, seed: 3}
grain: {shape: sphere, equivalent_diameter_m: 0.01}
")
execute_process(COMMAND ${CMD} bed ${WORK}/bed.yaml --out ${WORK}/bed RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/bed/bed.ilbed)
  message(FATAL_ERROR "interlock bed failed (${rc}): ${out} ${err}")
endif()
file(WRITE ${WORK}/wheel.yaml "preset: quick
bed: {file: bed/bed.ilbed}
wheel: {radius_m: 0.05, width_m: 0.06, cleats: 12, cleat_height_m: 0.003, segments: 48}
rig: {slips: [0.3], load_N: 20, ramp_time_s: 0.02, spinup_time_s: 0.01, drive_time_s: 0.04, margin_m: 0.06, start_x_m: 0.06, output_interval_s: 0.002}
output: {checkpoint_every_s: 0, vtk_snapshots: 1}
threads: 2
")
execute_process(COMMAND ${CMD} wheel ${WORK}/wheel.yaml --out ${WORK}/a RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "uninterrupted run failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${CMD} wheel ${WORK}/wheel.yaml --out ${WORK}/b --stop-after-steps 900 --threads 1
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR NOT err MATCHES "continue with --resume")
  message(FATAL_ERROR "stop-after-steps did not stop with a checkpoint (${rc}): ${err}")
endif()
execute_process(COMMAND ${CMD} wheel ${WORK}/wheel.yaml --out ${WORK}/b --resume RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "resuming from")
  message(FATAL_ERROR "resume failed (${rc}): ${out} ${err}")
endif()
foreach(f series.csv contacts.csv)
  file(READ ${WORK}/a/slip_+0.300_w2.00/${f} A)
  file(READ ${WORK}/b/slip_+0.300_w2.00/${f} B)
  if(NOT A STREQUAL B)
    message(FATAL_ERROR "${f} of the resumed run differs from the uninterrupted run")
  endif()
endforeach()
foreach(f summary.json sweep.csv)
  if(NOT EXISTS ${WORK}/b/slip_+0.300_w2.00/summary.json OR NOT EXISTS ${WORK}/b/sweep.csv)
    message(FATAL_ERROR "missing output ${f}")
  endif()
endforeach()
file(READ ${WORK}/a/slip_+0.300_w2.00/summary.json SA)
file(READ ${WORK}/b/slip_+0.300_w2.00/summary.json SB)
string(REGEX MATCH "\"dp_N\": [^,]*" DA "${SA}")
string(REGEX MATCH "\"dp_N\": [^,]*" DB "${SB}")
if(NOT DA STREQUAL DB OR DA STREQUAL "")
  message(FATAL_ERROR "summary DP differs: ${DA} vs ${DB}")
endif()
# Bad configs: the file, the field and the fix.
function(expect_config_error name text pattern)
  file(WRITE ${WORK}/${name}.yaml "${text}")
  execute_process(COMMAND ${CMD} wheel ${WORK}/${name}.yaml RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${name}: error not named as '${pattern}': ${err}")
  endif()
endfunction()
expect_config_error(bad1 "bed: {file: bed/bed.ilbed}\nrig: {slips: [0.3, 1.5]}\n" "bad1.yaml: field 'rig.slips.1.': value 1.5")
expect_config_error(bad2 "bed: {file: bed/bed.ilbed}\nrig: {slipz: [0.3]}\n" "slipz")
expect_config_error(bad3 "bed: {file: no_such.ilbed}\n" "no_such.ilbed: cannot open the bed file")
file(WRITE ${WORK}/corrupt.ilbed "ILBED\r\n\x1a junk")
expect_config_error(bad4 "bed: {file: corrupt.ilbed}\n" "corrupt.ilbed")
# A time step above the stability bound is refused with the bound.
expect_config_error(bigdt "preset: quick\nbed:\n  preset: quick\n  run: {dt_safety: 0.8}\n"
  "bigdt.yaml: field 'bed.run.dt_safety': value 0.8 .fraction of the Rayleigh time. is outside \\[0.01, 0.5\\]")
# NaN and Inf anywhere are refused as not finite.
expect_config_error(nan "bed: {file: bed/bed.ilbed}\nrig: {load_N: .nan}\n" "nan.yaml: field 'rig.load_N': is not a finite number")
expect_config_error(inf "bed: {file: bed/bed.ilbed}\nrig: {drive_time_s: .inf}\n" "inf.yaml: field 'rig.drive_time_s': is not a finite number")
# A heavy wheel on a one-layer bed digs to the floor: the stop names the floor and the bed depth
# needed, not the time step.
file(WRITE ${WORK}/floor.yaml "preset: quick
bed:
  preset: quick
  bed: {name: shallow, length_m: 0.24, width_m: 0.1, depth_m: 0.02, layers: 1, closed_loop: false, seed: 3}
  grain: {shape: sphere, equivalent_diameter_m: 0.01}
wheel: {radius_m: 0.05, width_m: 0.06, cleats: 12, cleat_height_m: 0.003, segments: 48}
rig: {slips: [0.9], load_N: 600, ramp_time_s: 0.02, spinup_time_s: 0.01, drive_time_s: 0.05, margin_m: 0.06, start_x_m: 0.09, output_interval_s: 0.002}
output: {checkpoint_every_s: 0, vtk_snapshots: 0}
threads: 1
")
execute_process(COMMAND ${CMD} wheel ${WORK}/floor.yaml --out ${WORK}/floor RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "unstable at step [0-9]+ .*particle [0-9]+: overlap .*The wheel has reached the floor: its lowest point is .* mm above it.*Use a bed at least [0-9.]+ mm deep")
  message(FATAL_ERROR "a wheel crushing grains on the floor was not named as such (${rc}): ${err}")
endif()
if(err MATCHES "smaller time step:")
  message(FATAL_ERROR "the floor case still suggests a smaller time step: ${err}")
endif()

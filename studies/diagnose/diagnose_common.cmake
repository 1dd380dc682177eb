# SPDX-License-Identifier: GPL-3.0-or-later
# Shared by tests/diagnose_cli_case.cmake and tests/science_hidden_effects.cmake: synthetic
# "measured" data from the truth sweep in WORK/truth, then `interlock diagnose` of it against
# WORK/wheel.yaml with WORK/plan.yaml (runs in the plan's runs_dir).
#   synth_and_diagnose(CMD WORK NAME SEED <synth-data options...>)
# writes WORK/NAME.csv and WORK/diag-NAME/, stops on a failed command, and sets DIAG_JSON (the
# text of diagnosis.json), DIAG_CAUSE and DIAG_VERDICT in the caller.
function(synth_and_diagnose CMD WORK NAME SEED)
  execute_process(COMMAND ${CMD} synth-data ${WORK}/truth ${ARGN} --seed ${SEED} --out ${WORK}/${NAME}.csv
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "synth-data ${NAME} failed (${rc}): ${o} ${e}")
  endif()
  execute_process(COMMAND ${CMD} diagnose ${WORK}/${NAME}.csv --baseline ${WORK}/wheel.yaml --plan ${WORK}/plan.yaml
    --out ${WORK}/diag-${NAME} --jobs 2 RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "diagnose ${NAME} failed (${rc}): ${o} ${e}")
  endif()
  file(READ ${WORK}/diag-${NAME}/diagnosis.json J)
  string(JSON cause GET "${J}" cause)
  string(JSON verdict GET "${J}" verdict)
  set(DIAG_JSON "${J}" PARENT_SCOPE)
  set(DIAG_CAUSE "${cause}" PARENT_SCOPE)
  set(DIAG_VERDICT "${verdict}" PARENT_SCOPE)
endfunction()

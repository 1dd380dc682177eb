# The study configs shipped in studies/configs/ are read the way a run reads them: every
# verdict_*, converge_* and sweep_* config with --report into a fresh folder, which parses the
# config, builds every variant (its bed spec validated, e.g. a broad size distribution that must
# fit its layers) and runs nothing: exit 6 (cases not finished) or 0, never a config error (2). A field renamed in the code but not in a shipped config, or a
# candidate config that no longer builds, fails here instead of at the start of a cluster run.
# usage: cmake -DCMD=interlock -DCONFIGS=studies/configs -DWORK=dir -P study_configs_case.cmake
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(n 0)
foreach(kind verdict converge sweep)
  file(GLOB configs ${CONFIGS}/${kind}_*.yaml)
  foreach(cfg ${configs})
    get_filename_component(name ${cfg} NAME_WE)
    execute_process(COMMAND ${CMD} ${kind} ${cfg} --report --out ${WORK}/${name}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT (rc EQUAL 0 OR rc EQUAL 6))
      message(FATAL_ERROR "${kind} ${cfg} --report exited ${rc}:\n${err}")
    endif()
    math(EXPR n "${n} + 1")
  endforeach()
endforeach()
if(n LESS 5)
  message(FATAL_ERROR "only ${n} study configs found under ${CONFIGS}: the glob is wrong")
endif()
message(STATUS "${n} shipped study configs read and their variants built")

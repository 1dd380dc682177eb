# Shared by table_case.cmake and plot_case.cmake: a fresh WORK folder with CONFIG copied to
# ${WORK}/good.yaml, its soil path made absolute and its outputs redirected into WORK; the
# adjusted text stays in `text`, the config's folder in `src_dir`. Then runs `interlock table`.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
get_filename_component(src_dir ${CONFIG} DIRECTORY)
file(READ ${CONFIG} text)
string(REPLACE "../../wheel/soils/" "${src_dir}/../../wheel/soils/" text "${text}")
string(REPLACE "../../out/" "${WORK}/" text "${text}")
file(WRITE ${WORK}/good.yaml "${text}")
execute_process(COMMAND ${CMD} table ${WORK}/good.yaml RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "table failed: ${err}")
endif()

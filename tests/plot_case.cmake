include(${CMAKE_CURRENT_LIST_DIR}/table_config_copy.cmake)
file(WRITE ${WORK}/measured.csv "# synthetic points for the plot test\nslip,dp_N,dp_sd_N,sinkage_m\n0.1,20,3,0.012\n0.5,35,3,0.018\n")
execute_process(COMMAND /usr/bin/python3 ${PLOT} ${WORK}/sweep.png ${WORK}/table_wong_reece.json --measured ${WORK}/measured.csv
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/sweep.png)
  message(FATAL_ERROR "plot failed: ${err}")
endif()
# A DP-only file in kN (measured.hpp accepts any subset of the quantities, in its units) plots too.
file(WRITE ${WORK}/dp_only.csv "# DP only\nslip,dp_kN,dp_sd_N\n0.1,0.020,3\n0.5,0.035,3\n")
execute_process(COMMAND /usr/bin/python3 ${PLOT} ${WORK}/dp_only.png ${WORK}/table_wong_reece.json --measured ${WORK}/dp_only.csv
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/dp_only.png)
  message(FATAL_ERROR "plot of DP-only measured data failed: ${err}")
endif()
file(WRITE ${WORK}/bad.csv "slip,drawbar\n0.1,20\n")
execute_process(COMMAND /usr/bin/python3 ${PLOT} ${WORK}/bad.png ${WORK}/table_wong_reece.json --measured ${WORK}/bad.csv
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "bad.csv: header must contain")
  message(FATAL_ERROR "bad measured data not reported: ${err}")
endif()

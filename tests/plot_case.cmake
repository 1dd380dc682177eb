include(${CMAKE_CURRENT_LIST_DIR}/table_config_copy.cmake)
# plot_ok(NAME CSV): plots the table with the measured CSV into NAME.png, or stops.
function(plot_ok name csv)
  execute_process(COMMAND /usr/bin/python3 ${PLOT} ${WORK}/${name}.png ${WORK}/table_wong_reece.json --measured ${WORK}/${csv}
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/${name}.png)
    message(FATAL_ERROR "plot ${name} with ${csv} failed: ${err}")
  endif()
endfunction()
file(WRITE ${WORK}/measured.csv "# synthetic points for the plot test\nslip,dp_N,dp_sd_N,sinkage_m\n0.1,20,3,0.012\n0.5,35,3,0.018\n")
plot_ok(sweep measured.csv)
# A DP-only file in kN (measured.hpp accepts any subset of the quantities, in its units) plots too.
file(WRITE ${WORK}/dp_only.csv "# DP only\nslip,dp_kN,dp_sd_N\n0.1,0.020,3\n0.5,0.035,3\n")
plot_ok(dp_only dp_only.csv)
# The plotted numbers, read back from the plot's own lines (OUT.png.json): the table's DP at each
# slip as the table JSON has it, and the measured DP converted from kN to N (0.020 kN -> 20 N).
file(WRITE ${WORK}/check_plot.py [=[
import json, sys
P = json.load(open(sys.argv[1])); T = json.load(open(sys.argv[2]))
dp = {l["label"]: l for l in P["axes"][0]["lines"]}
m = dp.get("measured")
if not m or m["y"] != [20.0, 35.0] or m["x"] != [0.1, 0.5]:
    sys.exit("measured DP plotted as %s; the file says 0.020 and 0.035 kN at 0.1 and 0.5" % (m,))
tab = [l for k, l in dp.items() if k.startswith("wong-reece")]
if len(tab) != 1:
    sys.exit("the table's DP series is not on the plot: %s" % list(dp))
rows = sorted(T["rows"], key=lambda r: r["slip"])
if tab[0]["x"] != [r["slip"] for r in rows] or any(abs(y - r["dp_N"]) > 1e-9 for y, r in zip(tab[0]["y"], rows)):
    sys.exit("plotted DP %s differs from the table's %s" % (tab[0]["y"], [r["dp_N"] for r in rows]))
]=])
execute_process(COMMAND /usr/bin/python3 ${WORK}/check_plot.py ${WORK}/dp_only.png.json ${WORK}/table_wong_reece.json
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the plot does not show the numbers it was given: ${err}")
endif()
file(WRITE ${WORK}/bad.csv "slip,drawbar\n0.1,20\n")
execute_process(COMMAND /usr/bin/python3 ${PLOT} ${WORK}/bad.png ${WORK}/table_wong_reece.json --measured ${WORK}/bad.csv
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "bad.csv: header must contain")
  message(FATAL_ERROR "bad measured data not reported: ${err}")
endif()

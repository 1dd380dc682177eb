# Runs CMD ARGS and compares its JSON output with GOLDEN numerically (python3, rel 1e-9).
execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "command failed (${rc}): ${err}")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cli_out.json "${out}")
execute_process(COMMAND python3 -c "
import json,sys
a=json.load(open(sys.argv[1])); b=json.load(open(sys.argv[2]))
def cmp(x,y,p):
    if isinstance(x,dict):
        assert set(x)==set(y), p+': keys differ'
        for k in x: cmp(x[k],y[k],p+'.'+k)
    elif isinstance(x,list):
        assert len(x)==len(y), p+': lengths differ'
        for i,(u,v) in enumerate(zip(x,y)): cmp(u,v,p+'[%d]'%i)
    elif isinstance(x,float) or isinstance(y,float):
        assert abs(x-y) <= 1e-9*max(abs(x),abs(y))+1e-15, p+': %r vs %r'%(x,y)
    else:
        assert x==y, p+': %r vs %r'%(x,y)
cmp(a,b,'')
" ${CMAKE_CURRENT_BINARY_DIR}/cli_out.json ${GOLDEN} RESULT_VARIABLE prc ERROR_VARIABLE perr)
if(NOT prc EQUAL 0)
  message(FATAL_ERROR "output differs from ${GOLDEN}: ${perr}")
endif()

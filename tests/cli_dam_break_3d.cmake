# dam-break-3d-bench through its command line: at --fluid 2000 the column is 10 x 10 x 20
# cells (2 n^3 = 2000 exactly), three steps run with every pressure solve converged and
# the per-step CSV holds one row per step; --steps with --time is refused with exit code
# 2, and a --csv path that cannot be written with exit code 3, the command-line tool's.
# With --frames every second step: frames at steps 0, 2 and the last, 3, for the
# particles and the tank's surface, each listed in its .pvd.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${BENCH} --fluid 2000 --steps 3 --threads 2 --csv ${WORK}/steps.csv --frames ${WORK}/frames
                --frame-every 2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dam-break-3d-bench --fluid 2000 --steps 3: exit code ${rc}\n${out}\n${err}")
endif()
foreach(line "column 10 x 10 x 20 cells of dx = 0.1 m in a 40 x 20 x 30 tank" "particles: 2000 fluid,"
        "steps: 3 to t = " "fluid particle-steps per second: " "all particle-steps per second: "
        "  solve " "pressure iterations per step: mean " "bytes per fluid particle"
        "every pressure solve converged")
  string(FIND "${out}" "${line}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "dam-break-3d-bench does not print '${line}':\n${out}")
  endif()
endforeach()
file(STRINGS ${WORK}/steps.csv rows)
list(LENGTH rows n)
list(GET rows 0 header)
list(GET rows 3 last)
if(NOT n EQUAL 4 OR NOT header MATCHES "^step,t,dt,iterations," OR NOT last MATCHES "^3,")
  message(FATAL_ERROR "steps.csv: expected a header and steps 1 to 3, got ${n} lines:\n${rows}")
endif()

foreach(step 00000 00002 00003)
  foreach(f frames/${step}.vtp surfaces/0-${step}.vtp)
    if(NOT EXISTS ${WORK}/frames/${f})
      message(FATAL_ERROR "dam-break-3d-bench --frames: ${f} is missing")
    endif()
  endforeach()
endforeach()
file(READ ${WORK}/frames/surfaces/0-00003.vtp surface LIMIT 400)
if(NOT surface MATCHES "NumberOfPoints=\"8\"" OR NOT surface MATCHES "NumberOfPolys=\"5\"")
  message(FATAL_ERROR "the tank's surface is not the box's eight corners and five faces:\n${surface}")
endif()
foreach(pvd frames.pvd tank.pvd)
  file(STRINGS ${WORK}/frames/${pvd} entries REGEX "<DataSet ")
  list(LENGTH entries n)
  if(NOT n EQUAL 3)
    message(FATAL_ERROR "${pvd} lists ${n} frames, expected 3")
  endif()
endforeach()

execute_process(COMMAND ${BENCH} --steps 3 --time 1 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "excludes")
  message(FATAL_ERROR "dam-break-3d-bench --steps 3 --time 1: exit ${rc}, expected 2\n${err}")
endif()
execute_process(COMMAND ${BENCH} --fluid 2000 --steps 1 --threads 2 --csv ${WORK} RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR NOT err MATCHES "cannot write --csv file")
  message(FATAL_ERROR "dam-break-3d-bench --csv DIRECTORY: exit ${rc}, expected 3\n${err}")
endif()
message(STATUS "ok")

# Runs one command line and checks its exit code AND its output (ctest's
# PASS_REGULAR_EXPRESSION alone ignores the exit code).
#   cmake -DCOMMAND=exe@@arg@@... -DEXIT=0|nonzero|N -DOUTPUT=regex
#         [-DONE_LINE_ERROR=ON] [-DABSENT=path@@...] [-DCLEAN=path@@...] -P check_cli.cmake
# Arguments are separated by "@@" (ctest splits ';'-lists).  OUTPUT is matched
# against stdout + stderr.  ONE_LINE_ERROR: stderr is exactly one line.
# ABSENT: paths that must not exist afterwards (no partial output).  CLEAN:
# paths removed before the run.
string(REPLACE "@@" ";" command "${COMMAND}")
if(DEFINED CLEAN)
  string(REPLACE "@@" ";" clean "${CLEAN}")
  file(REMOVE_RECURSE ${clean})
endif()
execute_process(COMMAND ${command} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(EXIT STREQUAL "nonzero")
  if(rc EQUAL 0)
    message(FATAL_ERROR "exit code 0, expected non-zero\n${all}")
  endif()
elseif(NOT rc EQUAL EXIT)
  message(FATAL_ERROR "exit code '${rc}', expected ${EXIT}\n${all}")
endif()
if(NOT all MATCHES "${OUTPUT}")
  message(FATAL_ERROR "output does not match '${OUTPUT}':\n${all}")
endif()
if(ONE_LINE_ERROR)
  string(REGEX REPLACE "\n$" "" trimmed "${err}")
  if(trimmed MATCHES "\n" OR trimmed STREQUAL "")
    message(FATAL_ERROR "stderr is not one line:\n${err}")
  endif()
endif()
if(DEFINED ABSENT)
  string(REPLACE "@@" ";" absent "${ABSENT}")
  foreach(path IN LISTS absent)
    if(EXISTS "${path}")
      message(FATAL_ERROR "'${path}' exists: output left behind")
    endif()
  endforeach()
endif()

# Runs one command line and checks what a user sees: fails unless it exits non-zero (or with
# EXIT_CODE when given) and its output (stderr, then stdout) matches EXPECT and, when
# given, does not match FORBID.
#   cmake "-DCOMMAND=<program;arg;...>" -DEXPECT=<regex> [-DFORBID=<regex>] [-DEXIT_CODE=<n>] -P cli_expect.cmake
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${err}${out}")  # the diagnostics first, then the result
if(DEFINED EXIT_CODE)
  if(NOT rc EQUAL EXIT_CODE)
    message(FATAL_ERROR "exit status ${rc}, expected ${EXIT_CODE}; output:\n${all}")
  endif()
elseif(rc EQUAL 0)
  message(FATAL_ERROR "exit status 0, expected a failure; output:\n${all}")
endif()
if(NOT all MATCHES "${EXPECT}")
  message(FATAL_ERROR "output does not match '${EXPECT}':\n${all}")
endif()
if(DEFINED FORBID AND all MATCHES "${FORBID}")
  message(FATAL_ERROR "output matches '${FORBID}', which it must not:\n${all}")
endif()

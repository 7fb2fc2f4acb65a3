# Runs PROGRAM with ARGS (joined by '|') and fails unless its exit code is EXPECT_EXIT and its stdout+stderr
# match the regular expression EXPECT_MATCH.
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND ${PROGRAM} ${args} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(NOT code STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "exit code ${code}, expected ${EXPECT_EXIT}\n--- output ---\n${all}")
endif()
if(NOT all MATCHES "${EXPECT_MATCH}")
  message(FATAL_ERROR "output does not match '${EXPECT_MATCH}'\n--- output ---\n${all}")
endif()
message(STATUS "ok: exit ${code}, output matches '${EXPECT_MATCH}'")

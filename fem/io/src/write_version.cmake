# Run at every build (cmake -P): the version every output header names, git
# describe of the source tree now, so a binary built after a commit names that
# commit.  configure_file rewrites the header only when the text changes, so
# an unchanged version recompiles nothing.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE GRANULAR_SOURCE_VERSION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR GRANULAR_SOURCE_VERSION STREQUAL "")
  set(GRANULAR_SOURCE_VERSION unknown)
endif()
configure_file("${INPUT}" "${OUTPUT}" @ONLY)

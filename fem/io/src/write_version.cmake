# Run at every build (cmake -P): the version every output header names, git
# describe of the source tree now, so a binary built after a commit names that
# commit.  "-dirty" means a tracked file outside data/ differs from that
# commit: the data a study run rewrites (logs, study.prm, records) does not
# change what the code computes, so it does not make the binaries built
# meanwhile dirty.  configure_file rewrites the header only when the text
# changes, so an unchanged version recompiles nothing.
execute_process(COMMAND git describe --always --tags
  WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE GRANULAR_SOURCE_VERSION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR GRANULAR_SOURCE_VERSION STREQUAL "")
  set(GRANULAR_SOURCE_VERSION unknown)
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no -- . ":(exclude)data"
    WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE changed
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE status_result)
  if(NOT status_result EQUAL 0 OR NOT changed STREQUAL "")
    string(APPEND GRANULAR_SOURCE_VERSION "-dirty")
  endif()
endif()
configure_file("${INPUT}" "${OUTPUT}" @ONLY)

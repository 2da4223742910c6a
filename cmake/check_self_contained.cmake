# A clean clone must pass its own tests: no tracked file may refer to the "shared" folder that
# sits beside the repository in the steering checkout (test data and specifications are vendored
# under tests/data/ and docs/).
# Run as: cmake -DSRC_DIR=<repository root> -P check_self_contained.cmake
find_package(Git QUIET)
if(NOT GIT_FOUND OR NOT EXISTS "${SRC_DIR}/.git")
  message(STATUS "not a git checkout: nothing to check")
  return()
endif()
execute_process(COMMAND ${GIT_EXECUTABLE} grep -n -I -e "\\.\\./shared" -e "shared/testdata"
                        -e "shared/docs" -e "shared/seed" -- . ":!cmake/check_self_contained.cmake"
                WORKING_DIRECTORY "${SRC_DIR}" OUTPUT_VARIABLE hits RESULT_VARIABLE rc)
if(rc EQUAL 0)
  message(FATAL_ERROR "these tracked lines depend on files outside the repository:\n${hits}")
endif()
message(STATUS "no tracked file refers to the shared folder beside the repository")

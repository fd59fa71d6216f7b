# Writes OUT (a header defining LOCSTUDIO_GIT_ID) from `git describe --always
# --dirty` in SOURCE_DIR, at build time, and only when the text changes, so a
# new commit (or a first edit after one) rebuilds the one file that includes
# it. Run by the locstudio_git_id target: cmake -DSOURCE_DIR=.. -DOUT=.. -P this
find_package(Git QUIET)
set(id "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE id OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
set(text "// Written by cmake/LocstudioGitId.cmake at build time.\n#define LOCSTUDIO_GIT_ID \"${id}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()

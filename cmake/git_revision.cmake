# Writes OUT (a header defining DEMCAL_GIT_REVISION) from the source tree's HEAD at build time,
# "-dirty" appended when tracked files differ from it. Run on every build by the
# demcal_git_revision target; the file is rewritten only when the text changes, so provenance.cpp
# recompiles only after a commit. (A revision read once at configure time went stale on every
# incremental build: results carried the commit the build directory was configured at.)
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
  OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT rev)
  set(rev "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
    OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(changes)
    set(rev "${rev}-dirty")
  endif()
endif()
set(text "#pragma once\n#define DEMCAL_GIT_REVISION \"${rev}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()

# cmake -DSOURCE_DIR=... -DPROJECT_VERSION=... -DOUT=... -P revision.cmake
# Writes OUT from version.cpp.in with the version string of format/common/version.h: the project
# version, and the git revision of SOURCE_DIR when it is the top of a git checkout (not a tarball
# unpacked inside some other repository's tree). Run on every build; configure_file leaves OUT
# untouched when the text is the same, so only a new revision (or a change to ".dirty")
# recompiles that one file and relinks the tools.
set(CYLACC_VERSION_TEXT ${PROJECT_VERSION})
find_package(Git QUIET)
if(GIT_FOUND)
  set(git ${GIT_EXECUTABLE} -c safe.directory=${SOURCE_DIR} -C ${SOURCE_DIR})
  execute_process(COMMAND ${git} rev-parse --show-toplevel --short=12 HEAD
                  OUTPUT_VARIABLE lines OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE no_revision ERROR_QUIET)
  string(REPLACE "\n" ";" lines "${lines}")
  list(LENGTH lines count)
  if(NOT no_revision AND count EQUAL 2)
    list(GET lines 0 top)
    list(GET lines 1 revision)
    file(REAL_PATH ${top} top)
    file(REAL_PATH ${SOURCE_DIR} source)
  endif()
  if(NOT no_revision AND count EQUAL 2 AND top STREQUAL source AND revision MATCHES "^[0-9a-f]+$")
    set(CYLACC_VERSION_TEXT "${PROJECT_VERSION}+git.${revision}")
    execute_process(COMMAND ${git} status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE changes RESULT_VARIABLE no_status ERROR_QUIET)
    if(NOT no_status AND NOT changes STREQUAL "")
      string(APPEND CYLACC_VERSION_TEXT ".dirty")
    endif()
  endif()
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/version.cpp.in ${OUT} @ONLY)

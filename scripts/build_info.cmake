# Writes the build-information source (engine/core/build_info.cpp.in) with
# the current git revision. Run at every build (cmake -P); configure_file
# leaves the output untouched when nothing changed, so nothing recompiles.
# In: SOURCE_DIR, OUTPUT, GRANSEG_COMPILER, GRANSEG_FLAGS, GRANSEG_BUILD_TYPE.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE GRANSEG_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE GRANSEG_GIT_DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRANSEG_GIT_REVISION)
  set(GRANSEG_GIT_REVISION "unknown")
elseif(GRANSEG_GIT_DIRTY)
  set(GRANSEG_GIT_REVISION "${GRANSEG_GIT_REVISION}-dirty")
endif()
configure_file(${SOURCE_DIR}/engine/core/build_info.cpp.in ${OUTPUT} @ONLY)

# Writes OUTPUT, the engine's version function: the project version and the source tree's commit
# ("0.1.0+3e1b0904e2a1", "-dirty" when the tree has uncommitted changes, "+unknown" without git), so that
# every stored result names the code it came from. Run at every build; the file is rewritten only when the
# text changes, so an unchanged tree relinks nothing.
set(commit "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} describe --always --dirty --abbrev=12 --exclude=*
                  OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
  if(NOT failed AND described)
    set(commit "${described}")
  endif()
endif()
set(text "// Written by cmake/engine_version.cmake at build time.\n#include \"engine/simulation.hpp\"\n\nnamespace ballast::engine {\nconst char* engine_version() { return \"${VERSION}+${commit}\"; }\n}  // namespace ballast::engine\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUTPUT} "${text}")
endif()

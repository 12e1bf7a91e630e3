# Writes include/ncsmac/version.hpp at every build (cmake -P): the project version and the git
# commit of the source tree, "-dirty" when it has uncommitted changes, or "unknown" outside a
# git checkout. The file is replaced only when its text changes, so a build without a new
# commit recompiles nothing.
#   cmake -DSOURCE_DIR=... -DOUTPUT=... -DVERSION=... -P write_version_header.cmake
set(revision unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(
    COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
            --exclude=*
    OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE status ERROR_QUIET)
  if(status EQUAL 0 AND described)
    set(revision "${described}")
  endif()
endif()
file(WRITE "${OUTPUT}.new" "#pragma once

namespace ncsmac {

inline constexpr const char* kVersion = \"${VERSION}\";
// The git commit the build was made from (\"-dirty\": with uncommitted changes), or
// \"unknown\" outside a git checkout.
inline constexpr const char* kSourceRevision = \"${revision}\";
// What --version prints and result stores record: \"0.1.0 (git 0123456789ab)\".
inline constexpr const char* kVersionAndRevision = \"${VERSION} (git ${revision})\";

}  // namespace ncsmac
")
file(COPY_FILE "${OUTPUT}.new" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.new")

// What built this binary, for summary.json and the reports. Defined in a
// source file that the build regenerates whenever the git revision changes
// (scripts/build_info.cmake), so a commit without a reconfigure still stamps
// the right revision, and only that one file recompiles.
#pragma once
namespace granseg::build_info {
extern const char* const git_revision;  // short hash, "-dirty" with uncommitted changes to tracked files
extern const char* const compiler;
extern const char* const flags;
extern const char* const build_type;
}  // namespace granseg::build_info

#pragma once
// pm-map-build as a function, so tests drive it end to end (CONVENTIONS §2).

#include <iosfwd>

namespace pm::mapbuild {

// Returns the exit code: 0 ok, 1 bad input / build failure, 2 bad command line.
// Results go to out, messages and the progress bar to err (the bar only when err is
// std::cerr on a terminal and --quiet is not given).
int runMapBuildTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err);
int runMapBuildTool(int argc, const char* const* argv);  // std::cout / std::cerr

}  // namespace pm::mapbuild

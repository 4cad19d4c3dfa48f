#pragma once
// pm-localize as a function, so tests drive it end to end (CONVENTIONS §2).

#include <iosfwd>

namespace pm::localize_tool {

// Exit code: 0 ok, 1 bad input or a log that broke off (outputs then hold the steps
// before it), 2 bad command line. Results go to out, messages to err; the progress bar
// is drawn only when err is std::cerr on a terminal and --quiet is not given.
int runLocalizeTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err);
int runLocalizeTool(int argc, const char* const* argv);

}  // namespace pm::localize_tool

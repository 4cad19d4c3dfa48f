#pragma once
// pm-localize as a function, so tests drive it end to end (CONVENTIONS §2).

#include <iosfwd>

namespace pm::localize_tool {

// Exit codes. A log that breaks off (a truncated CARMEN line, a rawlog cut inside an
// object) is not bad input the run refuses: the outputs hold every step before the cut
// and are valid, but a script must notice, so it has its own code.
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;  // bad file, config or reference; nothing usable done
constexpr int kExitUsage = 2;     // bad command line
constexpr int kExitPartial = 3;   // the log broke off; outputs valid up to there

// Results go to out, messages to err; the progress bar is drawn only when err is
// std::cerr on a terminal and --quiet is not given.
int runLocalizeTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err);
int runLocalizeTool(int argc, const char* const* argv);

}  // namespace pm::localize_tool

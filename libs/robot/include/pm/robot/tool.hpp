#pragma once
// pm-robot as a function, so tests drive it end to end (CONVENTIONS §2).

#include <iosfwd>

namespace pm::robot {

// Exit code: 0 ok (also after SIGINT/SIGTERM), 1 bad input or a failure at start,
// 2 bad command line. Messages go to err, --list-devices and --help to out.
int runRobotTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err);
int runRobotTool(int argc, const char* const* argv);

}  // namespace pm::robot

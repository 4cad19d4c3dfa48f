#pragma once
// pm-simulate msl as a function (the app dispatches its "msl" subcommand here).
#include <iosfwd>
namespace pm::sim_msl {
// argv[0] is the subcommand name ("msl"). Exit code: 0 ok, 1 bad input, 2 bad command line.
int runSimulateMslTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err);
}  // namespace pm::sim_msl

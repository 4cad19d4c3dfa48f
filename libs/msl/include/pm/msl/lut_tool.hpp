#pragma once
// pm-lut as a function (CONVENTIONS §2): build, apply, info, calibrate. docs/msl.md.
#include <iosfwd>
namespace pm::msl {
// Exit code: 0 ok, 1 bad input, 2 bad command line.
int runLutTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err);
}  // namespace pm::msl

// pm-localize's command line: the --compass spec.
#include <gtest/gtest.h>

#include <stdexcept>

#include "pm/localize_tool/options.hpp"

namespace pm::localize_tool {
namespace {

TEST(CompassSpec, NoneLogOrReference) {
  EXPECT_EQ(parseCompassSpec("none").kind, CompassSpec::Kind::kNone);
  EXPECT_EQ(parseCompassSpec("log").kind, CompassSpec::Kind::kLog);
  const CompassSpec r = parseCompassSpec("reference:../x/intel-corrected.log.gz");
  EXPECT_EQ(r.kind, CompassSpec::Kind::kReference);
  EXPECT_EQ(r.reference, "../x/intel-corrected.log.gz");
  for (const char* bad : {"", "reference:", "Reference:x", "gps"}) {
    EXPECT_THROW(parseCompassSpec(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace pm::localize_tool

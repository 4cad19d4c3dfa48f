#pragma once
// The one MRPT error-message cleaner. MRPT's exception texts stack one "Message:" block
// per nesting level and end in a call-stack backtrace; a user needs the cause.

#include <string>

namespace pm::mrpt_io {

// The innermost message, prefixed by the chain of objects being read when MRPT names
// them ("in CSensoryFrame > CObservation2DRangeScan: (EOF?) Cannot read ..."); a text
// without a "Message:" block gives its first line.
std::string describeMrptError(const std::string& what);

}  // namespace pm::mrpt_io

#pragma once
// Colour LUT files (docs/msl.md, "The LUT file"): read whole and checked, written atomically.
#include <string>

#include "pm/vision/colour_lut.hpp"

namespace pm::msl {
// Throws pm::io::InputError (missing, truncated, bad checksum...) naming the file and byte.
vision::ColourLut readLutFile(const std::string& path);
void writeLutFile(const std::string& path, const vision::ColourLut& lut);
}  // namespace pm::msl

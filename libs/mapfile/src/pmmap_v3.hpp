#pragma once
// Internal to libs/mapfile: version 3, a 2D field in sparse blocks laid out for mmap
// (docs/pmmap-format.md, "Version 3").

#include <cstddef>
#include <memory>
#include <string>

#include "pm/mapfile/pmmap.hpp"

namespace pm::mapfile::detail {

// The whole file's bytes (what encodePmMap returns for a kBlocks4 map).
std::string encodeV3(const MapData& map);
// Streams the same bytes through an atomic file.
void writeV3(const std::string& path, const MapData& map);
// Checks and builds the map from `size` bytes at `bytes` (a version-3 header already
// seen there); the blocks stay where they are, kept alive by `owner`.
MapData decodeV3(const char* bytes, std::size_t size, std::shared_ptr<const void> owner,
                 const std::string& name, const ReadOptions& options);
// Maps the file read-only (shared pages) and decodes it.
MapData mapV3(const std::string& path, const ReadOptions& options);

}  // namespace pm::mapfile::detail

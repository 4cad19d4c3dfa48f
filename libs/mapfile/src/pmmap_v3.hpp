#pragma once
// Internal to libs/mapfile: version 3, a 2D field in sparse blocks laid out for mmap
// (docs/pmmap-format.md, "Version 3").

#include <cstddef>
#include <memory>
#include <string>

#include "pm/field/cell_buffer.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace pm::mapfile::detail {

// The whole file's bytes (what encodePmMap returns for a kBlocks4 map).
std::string encodeV3(const MapData& map);
// Streams the same bytes through an atomic file.
void writeV3(const std::string& path, const MapData& map);
// Called with each range of the bytes the checks have read and will not read again, and
// given to the field's and the occupancy's buffers: a mapped file hands those pages back
// to the page cache; bytes in memory ignore it.
using pm::field::ReleasePages;
// Checks and builds the map from `size` bytes at `bytes` (a version-3 header already
// seen there); the blocks stay where they are, kept alive by `owner`.
MapData decodeV3(const char* bytes, std::size_t size, std::shared_ptr<const void> owner,
                 const std::string& name, const ReadOptions& options,
                 const ReleasePages& release = [](const void*, std::size_t) {});
// Maps the file read-only (shared pages) and decodes it.
MapData mapV3(const std::string& path, const ReadOptions& options);

}  // namespace pm::mapfile::detail

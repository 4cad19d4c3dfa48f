#pragma once
// Whole-file reading with transparent gzip / bzip2 decompression.

#include <string>

namespace pm::io {

enum class Compression { kNone, kGzip, kBzip2 };

// Decided by the magic bytes (1f 8b = gzip, "BZh" = bzip2); the extension is only used
// to complain when a ".gz"/".bz2" file does not carry the matching magic.
Compression detectCompression(const std::string& path, const std::string& head);

// Reads plain, .gz (multi-member streams concatenated) or .bz2 (multi-stream) into
// memory. Missing file, truncated or corrupt stream -> InputError naming the file and
// the compressed byte offset where it went wrong.
std::string readWholeFile(const std::string& path);

// Same on bytes already in memory; name is used in error messages.
std::string decompress(const std::string& bytes, const std::string& name);

}  // namespace pm::io

// Atomic output: a file is written to a temporary sibling, flushed to disk and
// renamed over the target, so a reader sees the old file or the whole new one,
// and a crash or a failed write never leaves a good earlier result damaged.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "plantshadow/core/error.h"

namespace plantshadow {

// Writes `contents` to `path` atomically. Creates missing parent folders.
Status WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

// Reads a whole file; the error names the file.
Result<std::string> ReadFile(const std::filesystem::path& path);

}  // namespace plantshadow

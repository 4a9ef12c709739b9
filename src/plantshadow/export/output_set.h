// OutputSet: a set of files rendered in memory and put into a folder as a whole.
//
// Contract of Commit(dir):
//   1. every file is written into a fresh staging folder inside `dir`
//      (dir/.staging-<pid>-<n>/...), each flushed to disk;
//   2. only when all of them are written, each is renamed over its target
//      (rename(2) is atomic per file), then the staging folder is removed.
// A failure in 1 (disk full, permissions) removes the staging folder and leaves
// every file of an earlier set untouched. Renaming within one file system does
// not fail in practice; if it does, the error says which files are already new.
// Files of an earlier set that the new set does not hold are left alone.
// Paths are relative ("layout.aml", "dae/T1.dae"); ".." and absolute paths are bugs.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "plantshadow/core/error.h"

namespace plantshadow {

class OutputSet {
 public:
  void Add(const std::string& relative_path, std::string contents);
  bool Has(const std::string& relative_path) const { return files_.count(relative_path) > 0; }
  const std::string& Get(const std::string& relative_path) const;
  const std::map<std::string, std::string>& files() const { return files_; }
  // Moves every file of `other` into this set (names must not clash: a bug).
  void Merge(OutputSet other);

  Status Commit(const std::filesystem::path& dir) const;

 private:
  std::map<std::string, std::string> files_;
};

}  // namespace plantshadow

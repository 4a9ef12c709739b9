#include "plantshadow/export/output_set.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

namespace plantshadow {
namespace {

Status WriteSynced(const std::filesystem::path& path, const std::string& contents) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return MakeError(ErrorCode::kIo, path.string() + ": cannot create: " + std::strerror(errno));
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      return MakeError(ErrorCode::kIo, path.string() + ": cannot write: " + why);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    return MakeError(ErrorCode::kIo, path.string() + ": cannot flush: " + why);
  }
  if (::close(fd) != 0) return MakeError(ErrorCode::kIo, path.string() + ": cannot close: " + std::strerror(errno));
  return Status::Ok();
}

bool IsSafeRelative(const std::string& p) {
  const std::filesystem::path path(p);
  if (p.empty() || path.is_absolute()) return false;
  for (const auto& part : path) {
    if (part == "..") return false;
  }
  return true;
}

}  // namespace

void OutputSet::Add(const std::string& relative_path, std::string contents) {
  PS_CHECK(IsSafeRelative(relative_path), "OutputSet: not a safe relative path: " + relative_path);
  files_[relative_path] = std::move(contents);
}

const std::string& OutputSet::Get(const std::string& relative_path) const {
  auto it = files_.find(relative_path);
  PS_CHECK(it != files_.end(), "OutputSet: no file " + relative_path);
  return it->second;
}

void OutputSet::Merge(OutputSet other) {
  for (auto& [path, contents] : other.files_) {
    PS_CHECK(!files_.count(path), "OutputSet: two exporters wrote " + path);
    files_[path] = std::move(contents);
  }
}

Status OutputSet::Commit(const std::filesystem::path& dir) const {
  static std::atomic<int> counter{0};
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return MakeError(ErrorCode::kIo, dir.string() + ": cannot create the output folder: " + ec.message());
  const std::filesystem::path staging =
      dir / (".staging-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)));
  std::filesystem::remove_all(staging, ec);
  auto fail = [&](Error e) {
    std::error_code ignored;
    std::filesystem::remove_all(staging, ignored);
    return Status(std::move(e));
  };
  for (const auto& [rel, contents] : files_) {
    const std::filesystem::path target = staging / rel;
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) return fail(MakeError(ErrorCode::kIo, target.parent_path().string() + ": cannot create: " + ec.message()));
    Status s = WriteSynced(target, contents);
    if (!s.ok()) return fail(s.error());
  }
  std::string renamed;
  for (const auto& [rel, contents] : files_) {
    const std::filesystem::path target = dir / rel;
    std::filesystem::create_directories(target.parent_path(), ec);
    if (!ec) std::filesystem::rename(staging / rel, target, ec);
    if (ec) {
      return fail(MakeError(ErrorCode::kIo, target.string() + ": cannot move into place: " + ec.message() +
                                                (renamed.empty() ? "" : " (already replaced:" + renamed + ")")));
    }
    renamed += " " + rel;
  }
  std::filesystem::remove_all(staging, ec);
  // Make the renames durable.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return Status::Ok();
}

}  // namespace plantshadow

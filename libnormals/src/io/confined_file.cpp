#include "confined_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include <sys/stat.h>

namespace normals::io::detail {

std::optional<std::filesystem::path> file_inside(const std::filesystem::path& canonical_folder,
                                                 const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  if (ec) return std::nullopt;
  const auto [d, q] = std::mismatch(canonical_folder.begin(), canonical_folder.end(), p.begin(), p.end());
  if (d != canonical_folder.end()) return std::nullopt;
  struct stat info {};
  if (::stat(p.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) return std::nullopt;  // no FIFO, device, folder
  return p;
}

std::optional<std::vector<unsigned char>> regular_file_content(const std::filesystem::path& path) {
  // Non-blocking: a FIFO swapped in after the check above must not stall the open.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  struct stat info {};
  if (fd < 0 || ::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    if (fd >= 0) ::close(fd);
    return std::nullopt;
  }
  std::vector<unsigned char> out(static_cast<std::size_t>(info.st_size));
  std::size_t got = 0;
  while (got < out.size()) {
    const ssize_t n = ::read(fd, out.data() + got, out.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  out.resize(got);  // a file that shrank while read: what it holds now
  return out;
}

}  // namespace normals::io::detail

// Reading whole files and writing them atomically.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace normals::io {

// The whole content of path ("-" reads standard input). Throws IoError naming the file.
std::string read_file(const std::string& path);

// The bytes of a file, held for as long as anything refers to them: a regular file is memory-mapped (no copy,
// no fresh memory to fault in: 141 MB in ~9 ms here, against 30-580 ms for read() into a new buffer); standard
// input, pipes and the like are read into memory. A mapped file that another process truncates does not kill
// the reader with SIGBUS: the missing pages read as zeros and changed() says so.
class FileContents {
 public:
  // `populate`: every page of a mapped file mapped at once (MAP_POPULATE: one call, not a fault per 4 KiB page);
  // false for a reader that maps ahead and releases as it goes (map_ahead, release), so that the file is never
  // resident whole. Throws IoError.
  static std::shared_ptr<const FileContents> open(const std::string& path, bool populate = true);
  static std::shared_ptr<const FileContents> hold(std::string bytes);

  std::string_view view() const { return {data_, size_}; }
  // Whether the mapped file shrank while it was being read (its vanished pages read as zeros): the reader
  // must then refuse what it read.
  bool changed() const;
  // For a mapped file (nothing for owned bytes or bytes outside view()), on the whole pages inside `bytes`:
  // map_ahead maps them at once before they are read (one call, not a fault per 4 KiB page); release lets go
  // of pages already read, so that a large file read once is not all resident to the end. The bytes stay
  // what they were: the page cache keeps the file, and reading a released page maps it again.
  void map_ahead(std::string_view bytes) const;
  void release(std::string_view bytes) const;

  ~FileContents();
  FileContents(const FileContents&) = delete;
  FileContents& operator=(const FileContents&) = delete;

 private:
  FileContents() = default;
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  void* mapping_ = nullptr;  // set when mapped
  int guard_ = -1;           // its slot in the SIGBUS guard, when mapped
  std::string owned_;        // the bytes when not mapped
};

// What a writer calls at record boundaries with the output it has produced so far: a file-backed caller passes
// one that writes the text out and clears it, so that a large output is never whole in memory. Empty: keep
// everything in `out`. maybe_drain calls it once `out` holds drain_threshold bytes.
using Drain = std::function<void(std::string& out)>;
constexpr std::size_t drain_threshold = std::size_t{1} << 22;
inline void maybe_drain(std::string& out, const Drain& drain) {
  if (drain && out.size() >= drain_threshold) drain(out);
}

// Calls produce(out, drain) to get the content, writes it (as drained, then the rest) to a temporary file beside
// path, and renames it into place only when everything succeeded, so a failure (an exception from produce, a
// full disk, a signal when install_signal_cleanup was called) leaves no partial file and the previous content
// of path intact. Replacing an existing file keeps its permissions and owner; a symbolic link is written
// through (its target replaced, the link kept); a read-only file, one with other hard links, a directory or a
// block device or socket is refused (IoError); a character device or FIFO (/dev/null, a terminal) is written
// to as it is. path "-" writes to standard output as it goes.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::string& out, const Drain& drain)>& produce);
// For content made whole: produce(out).
void write_file_atomically(const std::string& path, const std::function<void(std::string& out)>& produce);

// Makes SIGINT, SIGTERM, SIGHUP and SIGPIPE remove the temporary file write_file_atomically is writing before
// the process ends as it would have (for programs; a library caller may have its own handlers).
void install_signal_cleanup();

// Whether two paths name the same file (device and inode), so that an output never silently overwrites its input.
bool same_file(const std::string& a, const std::string& b);

}  // namespace normals::io

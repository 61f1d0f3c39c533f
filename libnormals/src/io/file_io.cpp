#include "normals/io/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <sys/mman.h>
#include <sys/stat.h>

#include "normals/io/io_error.h"

namespace normals::io {

namespace {

std::string read_stream(std::FILE* file, const std::string& path) {
  std::string content;
  char buffer[1 << 16];
  std::size_t got;
  while ((got = std::fread(buffer, 1, sizeof buffer, file)) > 0) content.append(buffer, got);
  if (std::ferror(file)) throw IoError(path, 0, -1, std::string("cannot read: ") + std::strerror(errno));
  return content;
}

}  // namespace

std::string read_file(const std::string& path) {
  if (path == "-") return read_stream(stdin, path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, 0, -1, "is a directory");
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw IoError(path, 0, -1, std::string("cannot open: ") + std::strerror(errno));
  std::string content;
  // Size the buffer once from the file size, so a large file is read without regrowth.
  if (std::fseek(file, 0, SEEK_END) == 0) {
    const long size = std::ftell(file);
    std::rewind(file);
    if (size > 0) {
      content.resize(static_cast<std::size_t>(size));
      const std::size_t got = std::fread(content.data(), 1, content.size(), file);
      content.resize(got);
      content += read_stream(file, path);  // a file that grew while being read
    }
  } else {
    content = read_stream(file, path);
  }
  const bool failed = std::ferror(file);
  std::fclose(file);
  if (failed) throw IoError(path, 0, -1, "cannot read");
  return content;
}

std::shared_ptr<const FileContents> FileContents::hold(std::string bytes) {
  std::shared_ptr<FileContents> contents(new FileContents);
  contents->owned_ = std::move(bytes);
  contents->data_ = contents->owned_.data();
  contents->size_ = contents->owned_.size();
  return contents;
}

std::shared_ptr<const FileContents> FileContents::open(const std::string& path) {
  if (path == "-") return hold(read_file(path));
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(path, 0, -1, std::string("cannot open: ") + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode) || info.st_size == 0) {
    ::close(fd);
    return hold(read_file(path));  // a directory, a pipe, an empty file: read_file says what it is
  }
  const auto size = static_cast<std::size_t>(info.st_size);
  // MAP_POPULATE faults the whole file in with one call: page faults are the expensive part here.
  void* mapping = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  ::close(fd);
  if (mapping == MAP_FAILED) return hold(read_file(path));
  std::shared_ptr<FileContents> contents(new FileContents);
  contents->mapping_ = mapping;
  contents->data_ = static_cast<const char*>(mapping);
  contents->size_ = size;
  return contents;
}

FileContents::~FileContents() {
  if (mapping_) ::munmap(mapping_, size_);
}

namespace {

void write_all(int fd, std::string_view bytes, const std::function<void(const char*)>& fail) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    written += static_cast<std::size_t>(n);
  }
}

}  // namespace

void write_file_atomically(const std::string& path,
                           const std::function<void(std::string& out, const Drain& drain)>& produce) {
  std::string content;
  if (path == "-") {
    const Drain to_stdout = [](std::string& out) {
      if (std::fwrite(out.data(), 1, out.size(), stdout) != out.size())
        throw IoError("<stdout>", 0, -1, "cannot write");
      out.clear();
    };
    produce(content, to_stdout);
    to_stdout(content);
    if (std::fflush(stdout) != 0) throw IoError("<stdout>", 0, -1, "cannot write");
    return;
  }
  const std::filesystem::path target(path);
  const std::filesystem::path directory = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + string.
  std::string hidden(1, '.');
  hidden += target.filename().string();
  hidden += ".tmp.XXXXXX";
  std::string temporary = (directory / hidden).string();
  const int fd = ::mkstemp(temporary.data());
  if (fd < 0)
    throw IoError(path, 0, -1, std::string("cannot create a temporary file beside it: ") + std::strerror(errno));
  bool cleaned_up = false;
  const auto fail = [&](const char* what) {
    const int saved = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    cleaned_up = true;
    throw IoError(path, 0, -1, std::string(what) + ": " + std::strerror(saved));
  };
  try {
    produce(content, [&](std::string& out) {
      write_all(fd, out, fail);
      out.clear();
    });
  } catch (...) {
    if (!cleaned_up) {  // produce itself failed: no partial file stays behind
      ::close(fd);
      ::unlink(temporary.c_str());
    }
    throw;
  }
  write_all(fd, content, fail);
  // mkstemp creates 0600; give the file the permissions an ordinary new file would get.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  if (::fsync(fd) != 0) fail("cannot flush");
  if (::close(fd) != 0) {
    ::unlink(temporary.c_str());
    throw IoError(path, 0, -1, std::string("cannot close: ") + std::strerror(errno));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temporary.c_str());
    throw IoError(path, 0, -1, std::string("cannot rename into place: ") + std::strerror(saved));
  }
}

void write_file_atomically(const std::string& path, const std::function<void(std::string& out)>& produce) {
  write_file_atomically(path, [&](std::string& out, const Drain&) { produce(out); });
}

}  // namespace normals::io

#include "normals/io/file_io.h"

#include <fcntl.h>
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdint>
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

namespace {

// Mappings whose file may shrink under us (another process truncating it): a read past the new end raises
// SIGBUS. The handler puts a page of zeros where the vanished page was and marks the mapping, so reading goes
// on harmlessly and the reader reports the change afterwards (FileContents::changed) instead of dying.
constexpr int guarded_slots = 16;
struct GuardedMapping {
  std::atomic<const char*> begin{nullptr};
  std::atomic<std::size_t> size{0};
  std::atomic<bool> changed{false};
};
GuardedMapping guarded[guarded_slots];
struct sigaction previous_bus_action {};

void on_bus_error(int signal, siginfo_t* info, void* context) {
  const char* address = static_cast<const char*>(info->si_addr);
  for (GuardedMapping& m : guarded) {
    const char* begin = m.begin.load();
    if (begin && address >= begin && address < begin + m.size.load()) {
      const long page = ::sysconf(_SC_PAGESIZE);
      void* at = reinterpret_cast<void*>(reinterpret_cast<std::uintptr_t>(address) & ~std::uintptr_t(page - 1));
      if (::mmap(at, static_cast<std::size_t>(page), PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0) !=
          MAP_FAILED) {
        m.changed.store(true);
        return;
      }
    }
  }
  // Not ours: as it would have been without this handler.
  if (previous_bus_action.sa_flags & SA_SIGINFO) {
    if (previous_bus_action.sa_sigaction) return previous_bus_action.sa_sigaction(signal, info, context);
  } else if (previous_bus_action.sa_handler != SIG_DFL && previous_bus_action.sa_handler != SIG_IGN) {
    return previous_bus_action.sa_handler(signal);
  }
  ::signal(SIGBUS, SIG_DFL);
  ::raise(SIGBUS);
}

int guard_mapping(const char* begin, std::size_t size) {
  static const bool installed = [] {
    struct sigaction action {};
    action.sa_sigaction = on_bus_error;
    action.sa_flags = SA_SIGINFO;
    sigemptyset(&action.sa_mask);
    return ::sigaction(SIGBUS, &action, &previous_bus_action) == 0;
  }();
  if (!installed) return -1;
  for (int i = 0; i < guarded_slots; ++i) {
    const char* expected = nullptr;
    if (guarded[i].begin.compare_exchange_strong(expected, begin)) {
      guarded[i].size.store(size);
      guarded[i].changed.store(false);
      return i;
    }
  }
  return -1;  // every slot taken: the caller reads the file instead
}

}  // namespace

bool FileContents::changed() const {
  return guard_ >= 0 && guarded[guard_].changed.load();
}

namespace {

// The whole pages inside `bytes`, where they lie in [data, data + size), advised `advice`.
void advise_pages(const char* data, std::size_t size, std::string_view bytes, int advice) {
  if (bytes.data() < data || bytes.data() + bytes.size() > data + size) return;
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto at = reinterpret_cast<std::uintptr_t>(bytes.data());
  const std::uintptr_t first = (at + page - 1) & ~(page - 1);
  const std::uintptr_t last = (at + bytes.size()) & ~(page - 1);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, advice);
}

}  // namespace

void FileContents::map_ahead(std::string_view bytes) const {
#if defined(MADV_POPULATE_READ)
  if (mapping_) advise_pages(data_, size_, bytes, MADV_POPULATE_READ);  // refused before Linux 5.14: no harm
#else
  if (mapping_) advise_pages(data_, size_, bytes, MADV_WILLNEED);
#endif
}

void FileContents::release(std::string_view bytes) const {
  if (mapping_) advise_pages(data_, size_, bytes, MADV_DONTNEED);
}

std::shared_ptr<const FileContents> FileContents::hold(std::string bytes) {
  std::shared_ptr<FileContents> contents(new FileContents);
  contents->owned_ = std::move(bytes);
  contents->data_ = contents->owned_.data();
  contents->size_ = contents->owned_.size();
  return contents;
}

std::shared_ptr<const FileContents> FileContents::open(const std::string& path, bool populate) {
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
  void* mapping = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | (populate ? MAP_POPULATE : 0), fd, 0);
  ::close(fd);
  if (mapping == MAP_FAILED) return hold(read_file(path));
  const int guard = guard_mapping(static_cast<const char*>(mapping), size);
  if (guard < 0) {
    ::munmap(mapping, size);
    return hold(read_file(path));
  }
  std::shared_ptr<FileContents> contents(new FileContents);
  contents->guard_ = guard;
  contents->mapping_ = mapping;
  contents->data_ = static_cast<const char*>(mapping);
  contents->size_ = size;
  return contents;
}

FileContents::~FileContents() {
  if (!mapping_) return;
  ::munmap(mapping_, size_);
  guarded[guard_].size.store(0);
  guarded[guard_].begin.store(nullptr);
}

namespace {

// Writes all of bytes to fd at `offset` (where the file's end is) and starts their disk write without waiting
// for it, so that the final fsync finds most of the file already written instead of writing it all while the
// caller waits. 0, or the errno of the failure.
int write_piece(int fd, std::string_view bytes, off_t offset) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    written += static_cast<std::size_t>(n);
  }
#ifdef SYNC_FILE_RANGE_WRITE
  ::sync_file_range(fd, offset, static_cast<off_t>(bytes.size()), SYNC_FILE_RANGE_WRITE);  // a FIFO: ESPIPE, no harm
#else
  (void)offset;
#endif
  return 0;
}

// The temporary file being written, for the signal handler: unlink is async-signal-safe, so Ctrl-C or
// SIGTERM mid-write leaves nothing behind (install_signal_cleanup).
char pending_temporary[PATH_MAX + 1];
std::atomic<bool> pending{false};

void remove_pending_and_reraise(int signal) {
  if (pending.load()) ::unlink(pending_temporary);
  ::signal(signal, SIG_DFL);
  ::raise(signal);
}

// A hidden name beside the target, within NAME_MAX however long the target's name is.
std::string temporary_name(const std::filesystem::path& target) {
  constexpr std::size_t suffix = 12;  // ".tmp.XXXXXX" and the leading '.'
  std::string name = target.filename().string();
  if (name.size() + suffix > NAME_MAX) name.resize(NAME_MAX - suffix);
  const std::filesystem::path directory = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::string hidden(1, '.');  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + string
  hidden += name;
  hidden += ".tmp.XXXXXX";
  return (directory / hidden).string();
}

// Writes everything produce makes to fd as it drains; `fail` throws, errno set. (A second thread writing each
// piece while the next is made was measured and bought nothing: the disk, not the formatting, sets the pace
// once each piece's disk write starts at once; see the bench's plain write.)
void produce_into(int fd, const std::function<void(std::string& out, const Drain& drain)>& produce,
                  const std::function<void(const char*)>& fail) {
  const auto check = [&](int error) {
    if (error == 0) return;
    errno = error;
    fail("cannot write");
  };
  std::string content;
  // Room for a drain's worth and the record that crosses it, at once: grown by doubling, each piece up to the
  // threshold was copied again (a tenth of a binary PLY write's time).
  content.reserve(2 * drain_threshold);
  off_t written = 0;
  produce(content, [&](std::string& out) {
    check(write_piece(fd, out, written));
    written += static_cast<off_t>(out.size());
    out.clear();
  });
  check(write_piece(fd, content, written));
}

// Standard output, a terminal, a FIFO, /dev/null: written to as they are, as a shell redirection would.
void write_in_place(const std::string& path, const std::function<void(std::string& out, const Drain& drain)>& produce) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(path, 0, -1, std::string("cannot open: ") + std::strerror(errno));
  const auto fail = [&](const char* what) {
    const int saved = errno;
    ::close(fd);
    throw IoError(path, 0, -1, std::string(what) + ": " + std::strerror(saved));
  };
  try {
    produce_into(fd, produce, fail);
  } catch (const IoError&) {
    throw;
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

}  // namespace

void install_signal_cleanup() {
  for (const int signal : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
    struct sigaction current {};
    ::sigaction(signal, nullptr, &current);
    if (current.sa_handler == SIG_IGN) continue;  // ignored on purpose (nohup): keep it so
    ::signal(signal, remove_pending_and_reraise);
  }
}

static std::filesystem::path replaced_target(const std::string& path) {
  // A symbolic link is written through: its target is replaced, the link stays.
  std::error_code ec;
  if (!std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec))) return path;
  const std::filesystem::path target = std::filesystem::canonical(path, ec);
  if (ec) throw IoError(path, 0, -1, "is a symbolic link to nowhere: " + ec.message());
  return target;
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::string& out, const Drain& drain)>& produce) {
  if (path == "-") {
    std::string content;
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
  const std::filesystem::path target = replaced_target(path);
  struct stat existing {};
  const bool exists = ::stat(target.c_str(), &existing) == 0;
  if (exists) {
    if (S_ISCHR(existing.st_mode) || S_ISFIFO(existing.st_mode)) return write_in_place(path, produce);
    if (S_ISDIR(existing.st_mode)) throw IoError(path, 0, -1, "is a directory");
    if (!S_ISREG(existing.st_mode)) throw IoError(path, 0, -1, "is not a regular file: it is not replaced");
    // Replacing must not change what the file is: refused where it would.
    if ((existing.st_mode & 0222) == 0 || ::access(target.c_str(), W_OK) != 0)
      throw IoError(path, 0, -1, "is read-only: it is not replaced");
    if (existing.st_nlink > 1)
      throw IoError(path, 0, -1,
                    "has " + std::to_string(existing.st_nlink - 1) +
                        " other hard link(s), which replacing it would break: write to another name");
  }
  std::string temporary = temporary_name(target);
  // The file and its registration for the signal handler come into being together: the cleanup signals wait
  // (blocked) until the name is registered, so none can leave the file behind.
  sigset_t cleanup_signals, previous_mask;
  sigemptyset(&cleanup_signals);
  for (const int signal : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaddset(&cleanup_signals, signal);
  ::pthread_sigmask(SIG_BLOCK, &cleanup_signals, &previous_mask);
  const int fd = ::mkstemp(temporary.data());
  const int mkstemp_error = errno;
  if (fd >= 0) {
    std::memcpy(pending_temporary, temporary.c_str(), std::min(temporary.size() + 1, sizeof pending_temporary));
    pending.store(temporary.size() < sizeof pending_temporary);
  }
  ::pthread_sigmask(SIG_SETMASK, &previous_mask, nullptr);
  if (fd < 0)
    throw IoError(path, 0, -1,
                  std::string("cannot create a temporary file beside it: ") + std::strerror(mkstemp_error));
  const auto forget = [&] {
    ::unlink(temporary.c_str());  // before forgetting it: a signal in between finds nothing left to remove
    pending.store(false);
  };
  const auto fail = [&](const char* what) {
    const int saved = errno;
    ::close(fd);
    forget();
    throw IoError(path, 0, -1, std::string(what) + ": " + std::strerror(saved));
  };
  try {
    produce_into(fd, produce, fail);
  } catch (const IoError&) {
    throw;  // fail cleaned up
  } catch (...) {
    ::close(fd);  // produce itself failed: no partial file stays behind
    forget();
    throw;
  }
  if (exists) {
    // The replaced file's permissions and owner; a new one gets those an ordinary new file would.
    if (::fchmod(fd, existing.st_mode & 07777) != 0) fail("cannot keep its permissions");
    if (::fchown(fd, existing.st_uid, existing.st_gid) != 0 && existing.st_uid != ::geteuid())
      fail("cannot keep its owner");
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);  // mkstemp creates 0600
  }
  if (::fsync(fd) != 0) fail("cannot flush");
  if (::close(fd) != 0) {
    const int saved = errno;
    forget();
    throw IoError(path, 0, -1, std::string("cannot close: ") + std::strerror(saved));
  }
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    const int saved = errno;
    forget();
    throw IoError(path, 0, -1, std::string("cannot rename into place: ") + std::strerror(saved));
  }
  pending.store(false);
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  return a != "-" && b != "-" && ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

void write_file_atomically(const std::string& path, const std::function<void(std::string& out)>& produce) {
  write_file_atomically(path, [&](std::string& out, const Drain&) { produce(out); });
}

}  // namespace normals::io

#include "rprime/posix/files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

namespace rprime::posix {
namespace {

std::string os_error(const std::string& what, const std::string& path) {
  return what + " '" + path + "': " + std::strerror(errno);
}

std::string dir_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string base_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::atomic<unsigned> temp_counter{0};

// A failure of kind f.
file_error failure(std::string message, file_fault f = file_fault::io) { return {{std::move(message)}, f}; }

// A failure whose fault is read from errno (call before anything resets it).
file_error failure_from_errno(std::string message) {
  return failure(std::move(message), errno == ENOENT || errno == ENOTDIR ? file_fault::not_found
                                     : errno == EISDIR                   ? file_fault::not_regular
                                                                         : file_fault::io);
}

// Removes "<name>.tmp.<pid>.<n>" files in `dir` left by processes that no
// longer exist (killed mid-save). Best effort: a live or unknown pid, or
// any other name, is left alone.
void remove_stale_temps(const std::string& dir, const std::string& name) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return;
  const std::string prefix = name + ".tmp.";
  const pid_t self = ::getpid();
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.size() <= prefix.size() || n.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = n.substr(prefix.size());
    const auto dot = rest.find('.');
    if (dot == 0 || dot == std::string::npos || dot > 9) continue;
    long pid = 0;
    bool digits = true;
    for (std::size_t i = 0; i < dot; ++i) {
      if (rest[i] < '0' || rest[i] > '9') digits = false;
      pid = pid * 10 + (rest[i] - '0');
    }
    if (!digits || pid <= 0 || pid == self) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    ::unlinkat(::dirfd(d), n.c_str(), 0);
  }
  ::closedir(d);
}

// A temporary file being written: closed and removed when it goes out of
// scope (an error return, or an allocation that throws), unless kept.
struct temp_file {
  const char* name;  // outlives this
  int fd;
  bool kept = false;
  temp_file(const char* n, int f) : name(n), fd(f) {}
  temp_file(const temp_file&) = delete;
  temp_file& operator=(const temp_file&) = delete;
  ~temp_file() {
    if (fd >= 0) ::close(fd);
    if (!kept) ::unlink(name);
  }
};

// write_file_atomic's work, for any bytes.
result<void, file_error> write_atomic(const std::string& path, const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  if (path.empty()) return failure("cannot write: empty file name");
  const std::string tmp_name = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(temp_counter++);
  const int fd = ::open(tmp_name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return failure_from_errno(os_error("cannot create", tmp_name));
  temp_file tmp(tmp_name.c_str(), fd);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, bytes + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return failure(os_error("cannot write", tmp_name));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) return failure(os_error("cannot fsync", tmp_name));
  tmp.fd = -1;
  if (::close(fd) != 0) return failure(os_error("cannot close", tmp_name));
  if (::rename(tmp_name.c_str(), path.c_str()) != 0) {
    return failure(os_error("cannot rename " + tmp_name + " to", path));
  }
  tmp.kept = true;
  const std::string dir = dir_of(path);
  remove_stale_temps(dir, base_of(path));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return failure(os_error("saved, but cannot open directory", dir));
  const bool synced = ::fsync(dfd) == 0;
  const std::string sync_error = synced ? std::string{} : os_error("saved, but cannot fsync directory", dir);
  ::close(dfd);
  if (!synced) return failure(sync_error);
  return {};
}

}  // namespace

result<void, file_error> write_file_atomic(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  return write_atomic(path, bytes.data(), bytes.size());
}

result<void, file_error> write_file_atomic(const std::string& path, std::string_view text) {
  return write_atomic(path, text.data(), text.size());
}

result<void, file_error> write_file_atomic(const std::string& path, const std::uint8_t* bytes, std::size_t size) {
  return write_atomic(path, bytes, size);
}

result<void, file_error> check_writable(const std::string& path) {
  if (path.empty()) return failure("cannot write: empty file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    return failure(
        "cannot write '" + path + "': " + (S_ISDIR(st.st_mode) ? "it is a directory" : "it is not a regular file"),
        file_fault::not_regular);
  }
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(temp_counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return failure_from_errno(os_error("cannot write: cannot create", tmp));
  ::close(fd);
  ::unlink(tmp.c_str());
  return {};
}

result<void, file_error> check_stream_writable(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      return failure("cannot write '" + path + "': it is a directory", file_fault::not_regular);
    }
    if (::access(path.c_str(), W_OK) != 0) return failure("cannot write '" + path + "': permission denied");
    return {};
  }
  return check_writable(path);
}

namespace {

// `p` without "./" components and repeated slashes.
std::string tidy(const std::string& p) {
  std::string out;
  std::size_t i = 0;
  while (i < p.size()) {
    const std::size_t slash = p.find('/', i);
    const std::string part = p.substr(i, slash == std::string::npos ? std::string::npos : slash - i);
    if (part != "." && !part.empty()) {
      if (!out.empty() || p[0] == '/') out += '/';
      out += part;
    }
    if (slash == std::string::npos) break;
    i = slash + 1;
  }
  return out;
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  return tidy(a) == tidy(b);
}

result<std::vector<std::uint8_t>, file_error> read_file(const std::string& path, std::size_t max_bytes) {
  std::vector<std::uint8_t> out;
  // O_NONBLOCK: opening a FIFO (or a device) must not wait for a writer;
  // such a file is refused below, before any read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return failure_from_errno(os_error("cannot open", path));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    file_error e = failure(os_error("cannot stat", path));
    ::close(fd);
    return e;
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return failure("'" + path + "' is not a regular file" +
                       (S_ISFIFO(st.st_mode)  ? " (a FIFO)"
                        : S_ISDIR(st.st_mode) ? " (a directory)"
                                              : ""),
                   file_fault::not_regular);
  }
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    ::close(fd);
    return failure("'" + path + "' is too large (" + std::to_string(st.st_size) + " bytes, limit " +
                       std::to_string(max_bytes) + ")",
                   file_fault::too_large);
  }
  std::uint8_t buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      file_error e = failure(os_error("cannot read", path));
      ::close(fd);
      return e;
    }
    if (n == 0) break;
    out.insert(out.end(), buf, buf + n);
    if (out.size() > max_bytes) {
      ::close(fd);
      return failure("'" + path + "' is too large", file_fault::too_large);
    }
  }
  ::close(fd);
  return out;
}

}  // namespace rprime::posix

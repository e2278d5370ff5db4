// Atomic writes with fsync-free rename (the rename is what makes a frame appear whole).
#include "pipeline/output_files.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "pipeline/input_error.hpp"

namespace meniscus::pipeline {
namespace fs = std::filesystem;

namespace {

std::string temp_name(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.string() + ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
}

void write_atomic(const fs::path& path, const void* data, size_t size) {
  const std::string tmp = temp_name(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
  const bool ok = std::fwrite(data, 1, size, f) == size;
  const int write_errno = errno;
  // A full disk may show only at fclose, when the buffer is flushed; either way the temp file
  // goes and the line says what: "<path>: cannot write: No space left on device".
  if (std::fclose(f) != 0 || !ok) {
    const int e = ok ? errno : write_errno;
    std::remove(tmp.c_str());
    throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(e));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error(path.string() + ": cannot rename into place: " + std::strerror(e));
  }
}

}  // namespace

void write_file_atomic(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  write_atomic(path, bytes.data(), bytes.size());
}

void write_file_atomic(const fs::path& path, const std::string& text) {
  write_atomic(path, text.data(), text.size());
}

fs::path prepare_output_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create output folder: " + ec.message());
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": output path exists and is not a folder");
  if (access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError(dir.string() + ": cannot write output folder: " + std::strerror(errno));
  }
  // access() says yes to root on read-only mounts; a real probe file tells the truth.
  const fs::path probe = dir / (".probe." + std::to_string(getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) throw InputError(dir.string() + ": cannot write output folder: " + std::strerror(errno));
  std::fclose(f);
  fs::remove(probe, ec);
  return dir;
}

namespace {

// The writer's pid of a temp_name(), or -1 for any other name.
long temp_file_pid(const std::string& name) {
  const size_t tmp = name.rfind(".tmp.");
  if (tmp == std::string::npos) return -1;
  const std::string rest = name.substr(tmp + 5);
  const size_t dot = rest.find('.');
  if (dot == 0 || dot == std::string::npos || dot + 1 == rest.size()) return -1;
  for (size_t i = 0; i < rest.size(); ++i) {
    if (i != dot && (rest[i] < '0' || rest[i] > '9')) return -1;
  }
  return std::stol(rest.substr(0, dot));
}

}  // namespace

int remove_stale_temp_files(const fs::path& dir) {
  int removed = 0;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const long pid = temp_file_pid(it->path().filename().string());
    if (pid <= 0 || pid > 1L << 30) continue;
    if (kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // its writer still runs
    if (fs::remove(it->path(), ec)) ++removed;
  }
  return removed;
}

std::string frame_file_name(const std::string& prefix, int frame, const std::string& ext) {
  char digits[16];
  std::snprintf(digits, sizeof digits, "%04d", frame);
  return prefix + digits + ext;
}

}  // namespace meniscus::pipeline

// Temporary-file-and-rename writing, so an interrupted save never leaves a half file.
#include "hyojo/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "hyojo/error.hpp"

namespace hyojo {

void write_file_atomically(const std::string& path, const std::function<void(std::FILE*)>& write) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw Error(path + ": cannot write (" + std::strerror(errno) + ")");
  try {
    write(f);
    if (std::fflush(f) != 0 || ::fsync(::fileno(f)) != 0 || std::ferror(f))
      throw Error(path + ": write failed (" + std::strerror(errno) + ")");
  } catch (...) {
    std::fclose(f);
    std::remove(tmp.c_str());
    throw;
  }
  if (std::fclose(f) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot replace (" + std::strerror(errno) + ")");
  }
}

}  // namespace hyojo

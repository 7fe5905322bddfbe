// Atomic file writes: the target either keeps its old content or gets the whole new one.
#pragma once
#include <cstdio>
#include <functional>
#include <string>

namespace hyojo {

// Calls `write` on a temporary file beside `path`, flushes it to disk and renames it over
// `path`. On any failure the temporary is removed and hyojo::Error names `path`.
void write_file_atomically(const std::string& path, const std::function<void(std::FILE*)>& write);

}  // namespace hyojo

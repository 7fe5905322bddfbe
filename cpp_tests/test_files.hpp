// File helpers the GoogleTest suite shares: a whole file read back as bytes.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace hyojo::test {

inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace hyojo::test

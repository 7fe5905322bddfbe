// The one exception type of the core; its message names the file, subject or field at fault.
#pragma once
#include <stdexcept>
#include <string>

namespace hyojo {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace hyojo

// The paper's eight expressions: neutral plus the seven that the model learns.
#pragma once
#include <array>
#include <string>

namespace hyojo {

inline constexpr std::array<const char*, 8> kAllExpressions = {
    "neutral", "a", "i", "u", "e", "o", "smile_closed", "smile_open"};

// Index into kAllExpressions, or -1 when the name is not one of them.
int expression_index(const std::string& name);

}  // namespace hyojo

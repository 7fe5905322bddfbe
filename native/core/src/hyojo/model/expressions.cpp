// Expression names of the paper's database.
#include "hyojo/model/expressions.hpp"

namespace hyojo {

int expression_index(const std::string& name) {
  for (size_t i = 0; i < kAllExpressions.size(); ++i)
    if (name == kAllExpressions[i]) return static_cast<int>(i);
  return -1;
}

}  // namespace hyojo

// The .hyojo model file: a versioned, checksummed container of named numeric arrays and strings.
// It holds data only, so loading a model can never run code.
#pragma once
#include <string>

#include "hyojo/model/model.hpp"

namespace hyojo {

inline constexpr unsigned kModelFormatVersion = 1;

void save_model(const std::string& path, const Model& model);  // atomic
Model load_model(const std::string& path);  // Error on a truncated, corrupted or newer file
// The same, from bytes in memory (`what` names the source in messages).
Model load_model_bytes(const std::string& bytes, const std::string& what);

}  // namespace hyojo

// libFuzzer harness: any bytes as a .hyojo model file. A file either is refused with hyojo::Error
// or loads into a model whose every use below stays in bounds (ASan/UBSan watch both).
//
// The input is a model file without its checksum: the harness sets the length field and appends
// the checksum, so mutations reach the array checks behind it instead of all failing the
// checksum (the checksum guards against damage, not against a file written wrong).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "hyojo/error.hpp"
#include "hyojo/model/archive.hpp"
#include "hyojo/model/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  constexpr size_t kHeader = 8 + 4 + 4 + 8;  // magic, version, flags, payload length
  std::string bytes(reinterpret_cast<const char*>(data), size);
  // The flags field is 0 in every file and ignored by the reader: a non-zero first byte there
  // leaves the input as it is, so the framing and the checksum are fuzzed too.
  if (size >= kHeader && data[12] == 0) {
    const uint64_t length = size - kHeader;
    std::memcpy(&bytes[16], &length, sizeof length);
    const uint64_t sum = hyojo::fnv1a64(bytes.data() + kHeader, length);
    bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  }
  try {
    const hyojo::Model model = hyojo::load_model_bytes(bytes, "fuzz.hyojo");
    // A loaded model is used the way the add-on uses it: every expression generated, a face
    // classified.
    Eigen::VectorXf displacement = Eigen::VectorXf::Zero(3 * model.vertex_count);
    for (const auto& e : model.expressions) model.add_target_displacement(e, 1.0, displacement);
    model.classify(displacement);
  } catch (const hyojo::Error&) {
  }
  return 0;
}

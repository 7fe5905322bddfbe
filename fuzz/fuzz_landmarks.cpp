// libFuzzer harness: any bytes as a landmark file, JSON, MeshLab .pp or CSV (the first byte picks
// which). Refused with hyojo::Error, or read into names and finite points of one count.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "hyojo/error.hpp"
#include "hyojo/mesh/landmarks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    hyojo::Landmarks lm;
    switch (data[0] % 3) {
      case 0: lm = hyojo::parse_landmarks_json(text, "fuzz.json"); break;
      case 1: lm = hyojo::parse_landmarks_pp(text, "fuzz.pp"); break;
      default: lm = hyojo::parse_landmarks_csv(text, "fuzz.csv"); break;
    }
    if (lm.points.rows() != lm.size() || !lm.points.allFinite()) std::abort();
  } catch (const hyojo::Error&) {
  }
  return 0;
}

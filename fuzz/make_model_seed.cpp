// Writes the model harness's seed: a small real model (8 synthetic subjects, 60 vertices) without
// its 8-byte checksum, which the harness appends, so the fuzzer starts from a file that loads and
// mutates its arrays rather than its framing.
#include <cstdio>
#include <filesystem>

#include "hyojo/model/model_file.hpp"
#include "synthetic_faces.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_model_seed OUT.hyojo\n");
    return 2;
  }
  hyojo::save_model(argv[1], hyojo::test_data::shared_model());
  std::filesystem::resize_file(argv[1], std::filesystem::file_size(argv[1]) - 8);
  return 0;
}

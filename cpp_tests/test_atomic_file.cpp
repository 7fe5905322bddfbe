// Atomic writes: a failed write leaves the old file whole and no temporary behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "hyojo/atomic_file.hpp"
#include "hyojo/error.hpp"
#include "test_files.hpp"

using namespace hyojo;
using hyojo::test::read_all;

TEST(AtomicFile, ReplacesTheWholeFileOrNothing) {
  const std::string dir = std::string(HYOJO_TEST_TMPDIR) + "/atomic";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/out.bin";
  write_file_atomically(path, [](std::FILE* f) { std::fputs("first", f); });
  EXPECT_EQ(read_all(path), "first");
  EXPECT_THROW(write_file_atomically(path, [](std::FILE* f) {
                 std::fputs("half of the second", f);
                 throw std::runtime_error("interrupted");
               }),
               std::runtime_error);
  EXPECT_EQ(read_all(path), "first");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);  // the temporary was removed
  try {
    write_file_atomically(dir + "/no/such/folder/x.bin", [](std::FILE*) {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/folder"), std::string::npos) << e.what();
  }
}

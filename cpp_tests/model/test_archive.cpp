// The record archive: round trips, and every kind of damage is caught and named.
#include <gtest/gtest.h>

#include <cstring>

#include "hyojo/error.hpp"
#include "hyojo/model/archive.hpp"

using namespace hyojo;

namespace {

const char kMagic[8] = {'T', 'E', 'S', 'T', 'A', 'R', 'C', '1'};

std::string sample_archive() {
  ArchiveWriter w;
  const double d[6] = {1.5, -2.0, 3.25, 0.0, 1e300, -1e-300};
  const int32_t i[3] = {7, -8, 2147483647};
  w.add("matrix", RecordType::F64, {2, 3}, d, sizeof d);
  w.add("ints", RecordType::I32, {3}, i, sizeof i);
  w.add_text("name", "hyojo \xe8\xa1\xa8\xe6\x83\x85");
  return w.finish(kMagic, 3);
}

}  // namespace

TEST(Archive, RoundTripsRecordsExactly) {
  const ArchiveReader r(sample_archive(), kMagic, 3, "test.arc");
  EXPECT_EQ(r.version(), 3u);
  ASSERT_TRUE(r.has("matrix"));
  EXPECT_FALSE(r.has("other"));
  const Record& m = r.get("matrix", RecordType::F64);
  EXPECT_EQ(m.shape, (std::vector<uint64_t>{2, 3}));
  ASSERT_EQ(m.bytes.size(), 6 * sizeof(double));
  double d[6];
  std::memcpy(d, m.bytes.data(), sizeof d);
  EXPECT_EQ(d[2], 3.25);
  EXPECT_EQ(d[4], 1e300);
  EXPECT_EQ(d[5], -1e-300);
  const Record& i = r.get("ints", RecordType::I32);
  int32_t v[3];
  std::memcpy(v, i.bytes.data(), sizeof v);
  EXPECT_EQ(v[1], -8);
  EXPECT_EQ(v[2], 2147483647);
  EXPECT_EQ(r.text("name"), "hyojo \xe8\xa1\xa8\xe6\x83\x85");
}

TEST(Archive, WrongTypeOrMissingRecordThrows) {
  const ArchiveReader r(sample_archive(), kMagic, 3, "test.arc");
  EXPECT_THROW(r.get("matrix", RecordType::F32), Error);
  EXPECT_THROW(r.get("absent", RecordType::F64), Error);
}

TEST(Archive, DamageIsDetectedAndNamesTheFile) {
  const std::string good = sample_archive();
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x20;  // one bit inside the payload: the checksum no longer matches
  std::string short_file = good.substr(0, good.size() - 3);
  std::string other_magic = good;
  other_magic[0] = 'X';
  for (const std::string* bad : {&flipped, &short_file, &other_magic}) {
    try {
      ArchiveReader(*bad, kMagic, 3, "damaged.arc");
      FAIL() << "accepted a damaged archive";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("damaged.arc"), std::string::npos) << e.what();
    }
  }
  // A newer version than the reader knows is refused rather than misread.
  EXPECT_THROW(ArchiveReader(good, kMagic, 2, "new.arc"), Error);
}

TEST(Archive, ChecksumIsTheFilesFnv1aVariant) {
  // The model files' checksum is FNV-1a 64 with offset basis 1469598103934665603, one digit short
  // of the published 14695981039346656037; every written file carries it, so it is pinned here.
  EXPECT_EQ(fnv1a64("", 0), 1469598103934665603ull);
  EXPECT_EQ(fnv1a64("a", 1), 0x44bd8ad473cd9906ull);
  EXPECT_EQ(fnv1a64("foobar", 6), 0x88fad7c0a8ff07f2ull);
  EXPECT_NE(fnv1a64("foobar", 6), fnv1a64("foobaz", 6));
}

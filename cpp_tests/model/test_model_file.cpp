// The .hyojo file: round trip, and damaged, truncated or future files rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <fstream>
#include <sstream>

#include "hyojo/error.hpp"
#include "hyojo/model/archive.hpp"
#include "hyojo/model/model_file.hpp"
#include "synthetic_faces.hpp"
#include "test_files.hpp"

using namespace hyojo;
using hyojo::test::read_all;

namespace {

std::string temp_path(const std::string& name) { return std::string(HYOJO_TEST_TMPDIR) + "/" + name; }

std::string error_of(const std::string& bytes) {
  try {
    load_model_bytes(bytes, "test.hyojo");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ModelFile, RoundTripKeepsEverything) {
  const Model& m = test_data::shared_model();
  const std::string path = temp_path("roundtrip.hyojo");
  save_model(path, m);
  const Model back = load_model(path);
  EXPECT_EQ(back.vertex_count, m.vertex_count);
  EXPECT_EQ(back.expressions, m.expressions);
  EXPECT_EQ(back.subjects, m.subjects);
  EXPECT_EQ(back.method, m.method);
  for (const auto& e : m.expressions) {
    EXPECT_EQ((back.target_displacement(e, 1.3) - m.target_displacement(e, 1.3)).cwiseAbs().maxCoeff(), 0.f) << e;
    EXPECT_EQ((back.classify(m.target_displacement(e, 1.0)) - m.classify(m.target_displacement(e, 1.0))).norm(), 0.0);
  }
  std::remove(path.c_str());
}

TEST(ModelFile, RejectsDamagedTruncatedAndFutureFiles) {
  const std::string path = temp_path("damaged.hyojo");
  save_model(path, test_data::shared_model());
  const std::string good = read_all(path);
  std::remove(path.c_str());
  ASSERT_EQ(error_of(good), "");

  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x40;
  EXPECT_NE(error_of(flipped).find("checksum"), std::string::npos) << error_of(flipped);

  EXPECT_NE(error_of(good.substr(0, good.size() - 100)).find("truncated"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, 12)).find("truncated"), std::string::npos);

  std::string future = good;
  future[8] = 99;  // format version field
  EXPECT_NE(error_of(future).find("newer"), std::string::npos) << error_of(future);

  EXPECT_NE(error_of("# just some text file\n").find("not a Hyojo model"), std::string::npos);
  EXPECT_THROW(load_model(temp_path("does-not-exist.hyojo")), Error);
}


// ---- files with a valid checksum whose arrays are made wrong ----
namespace {

constexpr char kModelMagic[8] = {'H', 'Y', 'O', 'J', 'O', 'M', 'D', 'L'};
using Records = std::map<std::string, Record>;

const std::string& good_model_bytes() {
  static const std::string bytes = [] {
    const std::string path = temp_path("valid.hyojo");
    save_model(path, test_data::shared_model());
    std::string b = read_all(path);
    std::remove(path.c_str());
    return b;
  }();
  return bytes;
}

Records good_records() { return ArchiveReader(good_model_bytes(), kModelMagic, 1, "test").records(); }

// The records written back with a fresh checksum, as a tool writing a wrong file would.
std::string rewrite(const Records& records) {
  ArchiveWriter w;
  for (const auto& [name, r] : records) w.add(name, r.type, r.shape, r.bytes.data(), r.bytes.size());
  return w.finish(kModelMagic, 1);
}

template <typename T>
void set_values(Record& r, std::vector<uint64_t> shape, const std::vector<T>& values) {
  r.shape = std::move(shape);
  r.bytes.assign(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}
template <typename T>
void put_value_at(Record& r, size_t i, T v) {
  ASSERT_LE((i + 1) * sizeof(T), r.bytes.size()) << "the test changes a value past its record";
  std::memcpy(r.bytes.data() + i * sizeof(T), &v, sizeof(T));
}
// Drops the last element of a vector record.
void shorten(Record& r, size_t element) {
  r.shape.back() -= 1;
  r.bytes.resize(r.bytes.size() - element);
}

struct BadModelCase {
  const char* name;
  std::function<void(Records&)> spoil;
  const char* field;  // the message must name it
};

void expect_refused(const BadModelCase& c) {
  Records records = good_records();
  c.spoil(records);
  const std::string message = error_of(rewrite(records));
  EXPECT_NE(message.find(c.field), std::string::npos) << c.name << ": " << message;
}

}  // namespace

TEST(ModelFile, RewrittenGoodFileStillLoads) { EXPECT_EQ(error_of(rewrite(good_records())), ""); }

TEST(ModelFile, RefusesArraysInconsistentWithTheHeaderOrEachOther) {
  const std::vector<BadModelCase> cases = {
      {"mean with 0 rows", [](Records& r) { set_values<float>(r["pca/mean"], {0, 0}, {}); }, "pca/mean"},
      {"basis with 0 rows",
       [](Records& r) {
         const uint64_t dims = r["pca/basis"].shape[1];
         set_values<float>(r["pca/basis"], {0, dims}, {});
       },
       "pca/basis"},
      {"NaN in the basis", [](Records& r) { put_value_at<float>(r["pca/basis"], 7, std::nanf("")); }, "pca/basis"},
      {"infinite mean", [](Records& r) { put_value_at<float>(r["pca/mean"], 0, INFINITY); }, "pca/mean"},
      {"classifier label out of range",
       [](Records& r) { put_value_at<int>(r["classifier/svm/labels"], 0, 1000); }, "classifier/svm/labels"},
      {"negative classifier label", [](Records& r) { put_value_at<int>(r["classifier/svm/labels"], 1, -5); },
       "classifier/svm/labels"},
      {"class count of 1e12", [](Records& r) { put_value_at<double>(r["classifier/params"], 3, 1e12); },
       "classifier/params"},
      {"support-vector counts too short", [](Records& r) { shorten(r["classifier/svm/class_sv_counts"], 4); },
       "classifier/svm/"},
      {"rho too short", [](Records& r) { shorten(r["classifier/svm/rho"], 8); }, "classifier/svm/"},
      {"prob_a too short", [](Records& r) { shorten(r["classifier/svm/prob_a"], 8); }, "classifier/svm/"},
      {"coefficients too short",
       [](Records& r) {
         Record& c = r["classifier/svm/coefficients"];
         c.shape[0] -= 1;
         c.bytes.resize(c.shape[0] * c.shape[1] * 8);
       },
       "classifier/svm/"},
      {"support vectors of the wrong width",
       [](Records& r) {
         Record& sv = r["classifier/svm/support_vectors"];
         sv.shape = {sv.shape[1], sv.shape[0]};
       },
       "classifier/svm/support_vectors"},
      {"unknown kernel", [](Records& r) { put_value_at<int>(r["classifier/svm/kernel"], 0, 7); },
       "classifier/svm/kernel"},
      {"transfer svm labels not +1/-1", [](Records& r) { put_value_at<int>(r["transfer/a/svm/labels"], 0, 3); },
       "transfer/a/svm/labels"},
      {"transfer centroid too short", [](Records& r) { shorten(r["transfer/a/centroid"], 8); }, "transfer/a/centroid"},
      {"face offsets out of order",
       [](Records& r) {
         set_values<int>(r["template/face_offsets"], {3}, {0, 3, 2});
         set_values<int>(r["template/face_indices"], {3}, {0, 1, 2});
       },
       "template/face_offsets"},
      {"face offsets past the indices",
       [](Records& r) {
         set_values<int>(r["template/face_offsets"], {2}, {0, 3});
         set_values<int>(r["template/face_indices"], {4}, {0, 1, 2, 0});
       },
       "template/face_offsets"},
      {"face index out of range",
       [](Records& r) {
         set_values<int>(r["template/face_offsets"], {2}, {0, 3});
         set_values<int>(r["template/face_indices"], {3}, {0, 1, 1 << 30});
       },
       "template/face_indices"},
      {"vertex count empty", [](Records& r) { set_values<int>(r["vertex_count"], {0}, {}); }, "vertex_count"},
      {"vertex count negative", [](Records& r) { put_value_at<int>(r["vertex_count"], 0, -3); }, "vertex_count"},
      {"template vertices of another count",
       [](Records& r) { set_values<float>(r["template/vertices"], {1, 3}, {0.f, 0.f, 0.f}); },
       "template/vertices"},
      {"landmark positions fewer than names",
       [](Records& r) {
         set_values<char>(r["template/landmark_names"], {4}, {'a', '\n', 'b', '\n'});
         set_values<float>(r["template/landmark_positions"], {1, 3}, {0.f, 0.f, 0.f});
       },
       "template/landmark_positions"},
      {"an expression named twice", [](Records& r) { r["expressions"].bytes = "a\na\ni\nu\ne\no\nsmile_closed\n"; },
       "expressions"},
      {"samples per expression too short", [](Records& r) { shorten(r["samples_per_expression"], 4); },
       "samples_per_expression"},
      {"unknown method", [](Records& r) { set_values<char>(r["method"], {5}, {'m', 'a', 'g', 'i', 'c'}); }, "method"},
      {"basis stored as a vector",
       [](Records& r) { r["pca/basis"].shape = {r["pca/basis"].shape[0] * r["pca/basis"].shape[1]}; }, "pca/basis"},
      {"has_svm of 2", [](Records& r) { put_value_at<int>(r["transfer/i/has_svm"], 0, 2); }, "transfer/i/has_svm"},
  };
  for (const auto& c : cases) expect_refused(c);
}

TEST(ModelFile, RefusesARecordClaiming10To12ElementsBeforeAllocating) {
  Records records = good_records();
  // 10^6 x 10^6 floats claimed, 0 bytes given: the product must not wrap or be allocated.
  records["pca/basis"].shape = {1000000, 1000000};
  std::string bytes = rewrite(records);
  EXPECT_NE(error_of(bytes).find("claims more elements"), std::string::npos) << error_of(bytes);
  records["pca/basis"].shape = {1ull << 32, 1ull << 32};  // wraps to 0 elements in 64 bits
  bytes = rewrite(records);
  EXPECT_NE(error_of(bytes).find("claims more elements"), std::string::npos) << error_of(bytes);
}

TEST(ModelFile, EmptyArraysLoad) {
  // A template without polygons or landmarks is a point set: empty records copy nothing.
  Records records = good_records();
  set_values<int>(records["template/face_offsets"], {1}, std::vector<int>{0});
  set_values<int>(records["template/face_indices"], {0}, {});
  records["template/landmark_names"].bytes.clear();
  records["template/landmark_names"].shape = {0};
  set_values<float>(records["template/landmark_positions"], {0, 3}, {});
  EXPECT_EQ(error_of(rewrite(records)), "");
}

// Saving and loading models as named arrays in the archive format (see archive.hpp).
#include "hyojo/model/model_file.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "hyojo/model/archive.hpp"
#include "hyojo/atomic_file.hpp"
#include "hyojo/error.hpp"

namespace hyojo {
namespace {

constexpr char kMagic[8] = {'H', 'Y', 'O', 'J', 'O', 'M', 'D', 'L'};

// ---- writing ----
template <typename Matrix>
void put_matrix(ArchiveWriter& w, const std::string& name, const Matrix& m) {
  using Scalar = typename Matrix::Scalar;
  const RecordType type = std::is_same<Scalar, float>::value    ? RecordType::F32
                          : std::is_same<Scalar, double>::value ? RecordType::F64
                                                                : RecordType::I32;
  // Always row-major on disk.
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm = m;
  w.add(name, type, {static_cast<uint64_t>(rm.rows()), static_cast<uint64_t>(rm.cols())}, rm.data(),
        rm.size() * sizeof(Scalar));
}
template <typename T>
void put_vector(ArchiveWriter& w, const std::string& name, const std::vector<T>& v) {
  const RecordType type = std::is_same<T, double>::value ? RecordType::F64 : RecordType::I32;
  w.add(name, type, {v.size()}, v.data(), v.size() * sizeof(T));
}
void put_scalar(ArchiveWriter& w, const std::string& name, double value) { put_vector(w, name, std::vector<double>{value}); }
void put_names(ArchiveWriter& w, const std::string& name, const std::vector<std::string>& names) {
  std::string joined;
  for (const auto& n : names) joined += n + '\n';
  w.add_text(name, joined);
}
void put_svm(ArchiveWriter& w, const std::string& p, const SvmModel& m) {
  put_vector(w, p + "kernel", std::vector<int>{static_cast<int>(m.kernel)});
  put_scalar(w, p + "gamma", m.gamma);
  put_vector(w, p + "labels", m.labels);
  put_vector(w, p + "class_sv_counts", m.class_sv_counts);
  put_matrix(w, p + "support_vectors", m.support_vectors);
  put_matrix(w, p + "coefficients", m.coefficients);
  put_vector(w, p + "rho", m.rho);
  put_vector(w, p + "prob_a", m.prob_a);
  put_vector(w, p + "prob_b", m.prob_b);
}

// ---- reading ----
// Every getter checks the record's type, rank and shape (a -1 extent takes any size) and that
// its numbers are finite, and names the file and field when they are not: a file with a valid
// checksum can still have been written wrong.
[[noreturn]] void field_error(const ArchiveReader& r, const std::string& name, const std::string& why) {
  throw Error(r.what() + ": model field '" + name + "' " + why);
}
template <typename Scalar>
constexpr RecordType record_type() {
  return std::is_same<Scalar, float>::value ? RecordType::F32
         : std::is_same<Scalar, double>::value ? RecordType::F64 : RecordType::I32;
}
std::string shape_text(const std::vector<uint64_t>& shape) {
  std::string t;
  for (uint64_t d : shape) t += (t.empty() ? "" : " x ") + std::to_string(d);
  return "[" + t + "]";
}
template <typename Scalar>
const Record& get_checked(const ArchiveReader& r, const std::string& name, std::vector<long long> expected) {
  const Record& rec = r.get(name, record_type<Scalar>());
  bool ok = rec.shape.size() == expected.size();
  for (size_t d = 0; ok && d < expected.size(); ++d) {
    ok = (expected[d] < 0 || rec.shape[d] == static_cast<uint64_t>(expected[d])) &&
         rec.shape[d] <= static_cast<uint64_t>(std::numeric_limits<int>::max());
  }
  if (!ok) {
    std::string want;
    for (long long d : expected) want += (want.empty() ? "" : " x ") + (d < 0 ? std::string("n") : std::to_string(d));
    field_error(r, name, "has shape " + shape_text(rec.shape) + ", expected [" + want + "]");
  }
  if (!std::is_integral<Scalar>::value) {
    const size_t n = rec.bytes.size() / sizeof(Scalar);
    for (size_t i = 0; i < n; ++i) {
      Scalar v;
      std::memcpy(&v, rec.bytes.data() + i * sizeof(Scalar), sizeof(Scalar));
      if (!std::isfinite(static_cast<double>(v))) field_error(r, name, "holds NaN or infinite numbers");
    }
  }
  return rec;
}
// Copies a record's payload; an empty one copies nothing (memcpy from or to null is undefined).
void copy_payload(void* out, const Record& rec) {
  if (!rec.bytes.empty()) std::memcpy(out, rec.bytes.data(), rec.bytes.size());
}
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> get_matrix(const ArchiveReader& r,
                                                                                  const std::string& name,
                                                                                  long long rows, long long cols) {
  const Record& rec = get_checked<Scalar>(r, name, {rows, cols});
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(rec.shape[0], rec.shape[1]);
  copy_payload(m.data(), rec);
  return m;
}
template <typename T>
std::vector<T> get_vector(const ArchiveReader& r, const std::string& name, long long size = -1) {
  const Record& rec = get_checked<T>(r, name, {size});
  std::vector<T> v(rec.shape[0]);
  copy_payload(v.data(), rec);
  return v;
}
// A row-vector record (1 x n) as a column vector of n.
Eigen::VectorXd get_row(const ArchiveReader& r, const std::string& name, long long size) {
  const RowMatrixXd m = get_matrix<double>(r, name, 1, size);
  return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
}
double get_scalar(const ArchiveReader& r, const std::string& name) { return get_vector<double>(r, name, 1)[0]; }
int get_int(const ArchiveReader& r, const std::string& name, int lo, int hi) {
  const int v = get_vector<int>(r, name, 1)[0];
  if (v < lo || v > hi)
    field_error(r, name, "is " + std::to_string(v) + ", expected " + std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}
std::vector<std::string> get_names(const ArchiveReader& r, const std::string& name) {
  std::vector<std::string> out;
  std::istringstream in(r.text(name));
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}
std::vector<std::string> get_unique_names(const ArchiveReader& r, const std::string& name) {
  std::vector<std::string> names = get_names(r, name);
  std::set<std::string> seen;
  for (const auto& n : names)
    if (n.empty() || !seen.insert(n).second) field_error(r, name, "has an empty or repeated name");
  return names;
}
SvmModel get_svm(const ArchiveReader& r, const std::string& p, Eigen::Index dims) {
  SvmModel m;
  m.kernel = static_cast<SvmKernel>(get_int(r, p + "kernel", 0, 2));
  m.gamma = get_scalar(r, p + "gamma");
  m.labels = get_vector<int>(r, p + "labels");
  m.class_sv_counts = get_vector<int>(r, p + "class_sv_counts");
  m.support_vectors = get_matrix<double>(r, p + "support_vectors", -1, dims);
  m.coefficients = get_matrix<double>(r, p + "coefficients", -1, -1);
  m.rho = get_vector<double>(r, p + "rho");
  m.prob_a = get_vector<double>(r, p + "prob_a");
  m.prob_b = get_vector<double>(r, p + "prob_b");
  check_svm(m, dims, r.what() + ": model field '" + p + "'");
  return m;
}
void check_labels(const ArchiveReader& r, const std::string& name, const std::vector<int>& labels,
                  const std::set<int>& allowed) {
  for (int label : labels)
    if (!allowed.count(label)) field_error(r, name, "has the label " + std::to_string(label) + ", which is out of range");
}

// Polygons: offsets start at 0, grow by at least 3 (a polygon has 3 or more corners), end at the
// index count; every index names a template vertex.
void check_faces(const ArchiveReader& r, const std::vector<int>& offsets, const std::vector<int>& indices,
                 int vertex_count) {
  if (offsets.empty() || offsets.front() != 0) field_error(r, "template/face_offsets", "must start at 0");
  for (size_t k = 1; k < offsets.size(); ++k)
    if (offsets[k] < offsets[k - 1] + 3)
      field_error(r, "template/face_offsets", "is out of order at polygon " + std::to_string(k - 1));
  if (offsets.back() != static_cast<int>(indices.size()))
    field_error(r, "template/face_offsets", "ends at " + std::to_string(offsets.back()) + " but there are " +
                                                std::to_string(indices.size()) + " face indices");
  for (int i : indices)
    if (i < 0 || i >= vertex_count)
      field_error(r, "template/face_indices", "refers to vertex " + std::to_string(i) + " of " +
                                                  std::to_string(vertex_count));
}

}  // namespace

void save_model(const std::string& path, const Model& m) {
  ArchiveWriter w;
  w.add_text("kind", "hyojo-expression-model");
  put_vector(w, "vertex_count", std::vector<int>{m.vertex_count});
  put_names(w, "expressions", m.expressions);
  put_names(w, "subjects", m.subjects);
  put_vector(w, "samples_per_expression", m.samples_per_expression);
  w.add_text("method", transfer_method_name(m.method));
  put_matrix(w, "pca/mean", RowMatrixXf(m.pca.mean.transpose()));
  put_matrix(w, "pca/basis", m.pca.basis);
  put_matrix(w, "pca/variances", RowMatrixXd(m.pca.variances.transpose()));
  put_scalar(w, "pca/total_variance", m.pca.total_variance);
  for (size_t e = 0; e < m.transfer.size(); ++e) {
    const TransferVector& t = m.transfer[e];
    const std::string p = "transfer/" + m.expressions[e] + "/";
    put_matrix(w, p + "centroid", RowMatrixXd(t.centroid.transpose()));
    put_matrix(w, p + "direction", RowMatrixXd(t.direction.transpose()));
    put_vector(w, p + "params", std::vector<double>{t.delta, t.C, t.gamma, t.cv_balanced_accuracy});
    put_vector(w, p + "has_svm", std::vector<int>{t.svm.empty() ? 0 : 1});
    if (!t.svm.empty()) {
      put_svm(w, p + "svm/", t.svm);
      put_matrix(w, p + "away", RowMatrixXd(t.away.transpose()));
    }
  }
  put_svm(w, "classifier/svm/", m.classifier.svm);
  put_vector(w, "classifier/params",
             std::vector<double>{m.classifier.C, m.classifier.gamma, m.classifier.cv_accuracy,
                                 double(m.classifier.classes)});
  put_matrix(w, "template/vertices", RowMatrixXf(m.template_vertices));
  put_vector(w, "template/face_offsets", m.face_offsets);
  put_vector(w, "template/face_indices", m.face_indices);
  put_names(w, "template/landmark_names", m.landmark_names);
  put_matrix(w, "template/landmark_positions", RowMatrixXf(m.landmark_positions));
  const std::string bytes = w.finish(kMagic, kModelFormatVersion);
  write_file_atomically(path, [&](std::FILE* f) { std::fwrite(bytes.data(), 1, bytes.size(), f); });
}

Model load_model_bytes(const std::string& bytes, const std::string& what) {
  ArchiveReader r(bytes, kMagic, kModelFormatVersion, what);
  if (r.text("kind") != "hyojo-expression-model") throw Error(what + ": not a Hyojo expression model");
  Model m;
  // 3V coordinates must fit an int, the index type of the mesh arrays.
  m.vertex_count = get_int(r, "vertex_count", 1, std::numeric_limits<int>::max() / 3);
  m.expressions = get_unique_names(r, "expressions");
  if (m.expressions.empty()) field_error(r, "expressions", "is empty");
  const long long classes = static_cast<long long>(m.expressions.size());
  m.subjects = get_names(r, "subjects");
  m.samples_per_expression = get_vector<int>(r, "samples_per_expression", classes);
  for (int n : m.samples_per_expression)
    if (n < 0) field_error(r, "samples_per_expression", "has a negative count");
  try {
    m.method = transfer_method_from_name(r.text("method"));
  } catch (const Error& e) {
    field_error(r, "method", std::string("is wrong: ") + e.what());
  }
  const long long dims = 3LL * m.vertex_count;
  m.pca.mean = get_matrix<float>(r, "pca/mean", 1, dims).row(0).transpose();
  m.pca.basis = get_matrix<float>(r, "pca/basis", -1, dims);
  const Eigen::Index k = m.pca.basis.rows();
  if (k == 0) field_error(r, "pca/basis", "has no components");
  m.pca.variances = get_row(r, "pca/variances", k);
  m.pca.total_variance = get_scalar(r, "pca/total_variance");
  if ((m.pca.variances.array() < 0).any() || m.pca.total_variance < 0)
    field_error(r, "pca/variances", "has a negative variance");
  for (const auto& e : m.expressions) {
    TransferVector t;
    t.method = m.method;
    const std::string p = "transfer/" + e + "/";
    t.centroid = get_row(r, p + "centroid", k);
    t.direction = get_row(r, p + "direction", k);
    const auto params = get_vector<double>(r, p + "params", 4);
    t.delta = params[0];
    t.C = params[1];
    t.gamma = params[2];
    t.cv_balanced_accuracy = params[3];
    if (get_int(r, p + "has_svm", 0, 1)) {
      t.svm = get_svm(r, p + "svm/", k);
      check_labels(r, p + "svm/labels", t.svm.labels, {1, -1});
      t.away = get_row(r, p + "away", k);
    }
    m.transfer.push_back(std::move(t));
  }
  m.classifier.svm = get_svm(r, "classifier/svm/", k);
  const auto cp = get_vector<double>(r, "classifier/params", 4);
  m.classifier.C = cp[0];
  m.classifier.gamma = cp[1];
  m.classifier.cv_accuracy = cp[2];
  // The class count is stored as a double: compared before the cast, which is undefined past int.
  if (cp[3] != double(classes)) field_error(r, "classifier/params", "says " + std::to_string(cp[3]) +
                                                                       " classes, the model has " + std::to_string(classes));
  m.classifier.classes = static_cast<int>(classes);
  std::set<int> class_ids;
  for (int c = 0; c < classes; ++c) class_ids.insert(c);
  check_labels(r, "classifier/svm/labels", m.classifier.svm.labels, class_ids);
  m.template_vertices = get_matrix<float>(r, "template/vertices", m.vertex_count, 3);
  m.face_offsets = get_vector<int>(r, "template/face_offsets");
  m.face_indices = get_vector<int>(r, "template/face_indices");
  check_faces(r, m.face_offsets, m.face_indices, m.vertex_count);
  m.landmark_names = get_unique_names(r, "template/landmark_names");
  m.landmark_positions =
      get_matrix<float>(r, "template/landmark_positions", static_cast<long long>(m.landmark_names.size()), 3);
  return m;
}

Model load_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": model file not found");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return load_model_bytes(buffer.str(), path);
}

}  // namespace hyojo

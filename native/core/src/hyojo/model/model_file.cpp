// Saving and loading models as named arrays in the archive format (see archive.hpp).
#include "hyojo/model/model_file.hpp"

#include <fstream>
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
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> get_matrix(const ArchiveReader& r,
                                                                                  const std::string& name) {
  const RecordType type = std::is_same<Scalar, float>::value    ? RecordType::F32
                          : std::is_same<Scalar, double>::value ? RecordType::F64
                                                                : RecordType::I32;
  const Record& rec = r.get(name, type);
  if (rec.shape.size() != 2) throw Error(r.what() + ": model field '" + name + "' is not a matrix");
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(rec.shape[0], rec.shape[1]);
  std::memcpy(m.data(), rec.bytes.data(), rec.bytes.size());
  return m;
}
template <typename T>
std::vector<T> get_vector(const ArchiveReader& r, const std::string& name) {
  const RecordType type = std::is_same<T, double>::value ? RecordType::F64 : RecordType::I32;
  const Record& rec = r.get(name, type);
  std::vector<T> v(rec.bytes.size() / sizeof(T));
  std::memcpy(v.data(), rec.bytes.data(), rec.bytes.size());
  return v;
}
double get_scalar(const ArchiveReader& r, const std::string& name) {
  const auto v = get_vector<double>(r, name);
  if (v.size() != 1) throw Error(r.what() + ": model field '" + name + "' is not a single number");
  return v[0];
}
std::vector<std::string> get_names(const ArchiveReader& r, const std::string& name) {
  std::vector<std::string> out;
  std::istringstream in(r.text(name));
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}
Eigen::VectorXd row_to_vector(const RowMatrixXd& m) { return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size()); }
SvmModel get_svm(const ArchiveReader& r, const std::string& p) {
  SvmModel m;
  m.kernel = static_cast<SvmKernel>(get_vector<int>(r, p + "kernel").at(0));
  m.gamma = get_scalar(r, p + "gamma");
  m.labels = get_vector<int>(r, p + "labels");
  m.class_sv_counts = get_vector<int>(r, p + "class_sv_counts");
  m.support_vectors = get_matrix<double>(r, p + "support_vectors");
  m.coefficients = get_matrix<double>(r, p + "coefficients");
  m.rho = get_vector<double>(r, p + "rho");
  m.prob_a = get_vector<double>(r, p + "prob_a");
  m.prob_b = get_vector<double>(r, p + "prob_b");
  return m;
}

void check(bool ok, const std::string& what, const std::string& field) {
  if (!ok) throw Error(what + ": model field '" + field + "' is inconsistent with the rest of the file");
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
  m.vertex_count = get_vector<int>(r, "vertex_count").at(0);
  m.expressions = get_names(r, "expressions");
  m.subjects = get_names(r, "subjects");
  m.samples_per_expression = get_vector<int>(r, "samples_per_expression");
  m.method = transfer_method_from_name(r.text("method"));
  m.pca.mean = get_matrix<float>(r, "pca/mean").row(0).transpose();
  m.pca.basis = get_matrix<float>(r, "pca/basis");
  m.pca.variances = row_to_vector(get_matrix<double>(r, "pca/variances"));
  m.pca.total_variance = get_scalar(r, "pca/total_variance");
  const Eigen::Index dims = m.pca.mean.size(), k = m.pca.basis.rows();
  check(dims == 3 * Eigen::Index(m.vertex_count), what, "pca/mean");
  check(m.pca.basis.cols() == dims && m.pca.variances.size() == k, what, "pca/basis");
  for (const auto& e : m.expressions) {
    TransferVector t;
    t.method = m.method;
    const std::string p = "transfer/" + e + "/";
    t.centroid = row_to_vector(get_matrix<double>(r, p + "centroid"));
    t.direction = row_to_vector(get_matrix<double>(r, p + "direction"));
    const auto params = get_vector<double>(r, p + "params");
    check(params.size() == 4 && t.centroid.size() == k && t.direction.size() == k, what, p + "params");
    t.delta = params[0];
    t.C = params[1];
    t.gamma = params[2];
    t.cv_balanced_accuracy = params[3];
    if (get_vector<int>(r, p + "has_svm").at(0)) {
      t.svm = get_svm(r, p + "svm/");
      t.away = row_to_vector(get_matrix<double>(r, p + "away"));
      check(t.svm.support_vectors.cols() == k && t.svm.coefficients.cols() == t.svm.support_vectors.rows() &&
                t.away.size() == k,
            what, p + "svm");
    }
    m.transfer.push_back(std::move(t));
  }
  m.classifier.svm = get_svm(r, "classifier/svm/");
  const auto cp = get_vector<double>(r, "classifier/params");
  check(cp.size() == 4 && m.classifier.svm.support_vectors.cols() == k, what, "classifier");
  m.classifier.C = cp[0];
  m.classifier.gamma = cp[1];
  m.classifier.cv_accuracy = cp[2];
  m.classifier.classes = static_cast<int>(cp[3]);
  const RowMatrixXf template_vertices = get_matrix<float>(r, "template/vertices");
  check(template_vertices.rows() == m.vertex_count && template_vertices.cols() == 3, what, "template/vertices");
  m.template_vertices = template_vertices;
  m.face_offsets = get_vector<int>(r, "template/face_offsets");
  m.face_indices = get_vector<int>(r, "template/face_indices");
  m.landmark_names = get_names(r, "template/landmark_names");
  m.landmark_positions = get_matrix<float>(r, "template/landmark_positions");
  check(!m.face_offsets.empty() && m.face_offsets.back() == static_cast<int>(m.face_indices.size()), what,
        "template/face_offsets");
  for (int i : m.face_indices) check(i >= 0 && i < m.vertex_count, what, "template/face_indices");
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

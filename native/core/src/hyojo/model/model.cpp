// Building the model (paper eqs. 1-2) and generating expressions from it (eq. 3).
#include "hyojo/model/model.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "hyojo/error.hpp"
#include "hyojo/model/expressions.hpp"

namespace hyojo {
// out += mean + sum_k c_k basis_k in one pass over `out`, blocked so a block stays in L1 across
// the K rows (K is 3-30). A BLAS gemv plus a mean pass would read and write the output several
// times and pay gemv's threading overhead. Compiled for AVX2+FMA too, picked at run time.
__attribute__((target_clones("arch=haswell", "default"))) void add_mean_and_combination(
    const float* __restrict mean, const float* __restrict basis, const float* __restrict c, Eigen::Index k_count,
    float* __restrict out, Eigen::Index dims) {
  constexpr Eigen::Index kBlock = 2048;
  for (Eigen::Index begin = 0; begin < dims; begin += kBlock) {
    const Eigen::Index end = std::min(dims, begin + kBlock);
    for (Eigen::Index j = begin; j < end; ++j) out[j] += mean[j];
    for (Eigen::Index k = 0; k < k_count; ++k) {
      const float* row = basis + k * dims;
      const float ck = c[k];
      for (Eigen::Index j = begin; j < end; ++j) out[j] += ck * row[j];
    }
  }
}

int Model::expression_id(const std::string& name) const {
  if (name == "neutral") return -1;
  for (size_t i = 0; i < expressions.size(); ++i)
    if (expressions[i] == name) return static_cast<int>(i);
  std::string known = "neutral";
  for (const auto& e : expressions) known += ", " + e;
  throw Error("unknown expression '" + name + "' (the model knows " + known + ")");
}

Eigen::VectorXf Model::displacement_at(const std::string& expression, double q, double p) const {
  const int e = expression_id(expression);
  if (e < 0 || p == 0.0) return Eigen::VectorXf::Zero(pca.mean.size());
  const TransferVector& tv = transfer[e];
  const Eigen::VectorXd coefficients = p * tv.centroid + tv.offset(p * q);
  // p S-bar + U (p f-bar + offset(p q)), written as a reconstruction plus the missing (p-1) S-bar.
  Eigen::VectorXf d = pca.reconstruct(coefficients);
  if (p != 1.0) d += static_cast<float>(p - 1.0) * pca.mean;
  return d;
}

void Model::add_target_displacement(const std::string& expression, double q, Eigen::Ref<Eigen::VectorXf> out) const {
  if (out.size() != pca.mean.size())
    throw Error("the output has " + std::to_string(out.size() / 3) + " vertices, the model has " +
                std::to_string(vertex_count));
  const int e = expression_id(expression);
  if (e < 0) return;
  const Eigen::VectorXf coefficients = target_coefficients(e, q);
  add_mean_and_combination(pca.mean.data(), pca.basis.data(), coefficients.data(), coefficients.size(),
                           out.data(), out.size());
}

Eigen::VectorXf Model::target_coefficients(int expression, double q) const {
  const TransferVector& tv = transfer[expression];
  return (tv.centroid + tv.offset(q)).cast<float>();
}

Eigen::VectorXf Model::target_displacement(const std::string& expression, double q) const {
  return displacement_at(expression, q, 1.0);
}

namespace {

void check_neutral(const Model& m, const Eigen::Ref<const Eigen::VectorXf>& neutral) {
  if (neutral.size() != 3 * m.vertex_count)
    throw Error("the face has " + std::to_string(neutral.size() / 3) + " vertices, the model's template has " +
                std::to_string(m.vertex_count) + "; register the face to the template first");
  if (!neutral.allFinite()) throw Error("the face has NaN or infinite coordinates");
}

void check_frames(int frames) {
  if (frames < 1) throw Error("frames must be at least 1, got " + std::to_string(frames));
}

}  // namespace

RowMatrixXf Model::sequence(const Eigen::Ref<const Eigen::VectorXf>& neutral, const std::string& expression,
                            double q, int frames, Easing easing, double a) const {
  check_neutral(*this, neutral);
  check_frames(frames);
  expression_id(expression);
  const bool curved = method == TransferMethod::SvmRbf;
  const Eigen::VectorXf target = target_displacement(expression, q);
  RowMatrixXf out(frames + 1, neutral.size());
  for (int i = 0; i <= frames; ++i) {
    const double p = ease(double(i) / frames, easing, a);
    out.row(i) = (neutral + (curved ? displacement_at(expression, q, p) : static_cast<float>(p) * target))
                     .transpose();
  }
  return out;
}

RowMatrixXf Model::transition(const Eigen::Ref<const Eigen::VectorXf>& neutral, const std::string& from,
                              double q_from, const std::string& to, double q_to, int frames, Easing easing,
                              double a) const {
  check_neutral(*this, neutral);
  check_frames(frames);
  const Eigen::VectorXf start = target_displacement(from, q_from);
  const Eigen::VectorXf change = target_displacement(to, q_to) - start;
  RowMatrixXf out(frames + 1, neutral.size());
  for (int i = 0; i <= frames; ++i) {
    const float p = static_cast<float>(ease(double(i) / frames, easing, a));
    out.row(i) = (neutral + start + p * change).transpose();
  }
  return out;
}

Eigen::VectorXd Model::classify(const Eigen::Ref<const Eigen::VectorXf>& displacement) const {
  if (displacement.size() != 3 * vertex_count)
    throw Error("classify: the displacement has " + std::to_string(displacement.size() / 3) +
                " vertices, the model has " + std::to_string(vertex_count));
  const Eigen::MatrixXd f = pca.project(displacement.transpose());
  return classifier.probabilities(f.row(0).transpose());
}

Model build_model(const TrainingSet& data, const BuildOptions& options) {
  const Eigen::Index n = data.expression_vertices.rows(), dims = data.expression_vertices.cols();
  const Eigen::Index subjects = data.neutral_vertices.rows();
  auto subject_name = [&](int s) {
    return s >= 0 && s < static_cast<int>(data.subject_names.size()) ? data.subject_names[s]
                                                                       : "#" + std::to_string(s);
  };
  if (dims % 3 != 0 || dims == 0) throw Error("meshes must be given as rows of 3V coordinates");
  if (data.neutral_vertices.cols() != dims)
    throw Error("neutral meshes have " + std::to_string(data.neutral_vertices.cols() / 3) +
                " vertices, expression meshes " + std::to_string(dims / 3));
  if (static_cast<Eigen::Index>(data.subject_of.size()) != n ||
      static_cast<Eigen::Index>(data.expression_of.size()) != n)
    throw Error("subject_of and expression_of need one entry per expression mesh");
  const int classes = static_cast<int>(kAllExpressions.size()) - 1;

  std::set<int> used_subjects;
  std::map<int, std::set<int>> subjects_per_class;
  std::set<std::pair<int, int>> seen;
  for (Eigen::Index i = 0; i < n; ++i) {
    const int s = data.subject_of[i], e = data.expression_of[i];
    if (s < 0 || s >= subjects) throw Error("expression mesh " + std::to_string(i) + " has no neutral");
    if (e < 0 || e >= classes) throw Error("subject " + subject_name(s) + ": expression index out of range");
    if (!seen.insert({s, e}).second)
      throw Error("subject " + subject_name(s) + " has expression '" + kAllExpressions[e + 1] + "' twice");
    used_subjects.insert(s);
    subjects_per_class[e].insert(s);
  }
  if (used_subjects.size() < 2)
    throw Error("the database needs at least 2 subjects with a neutral and expressions, found " +
                std::to_string(used_subjects.size()));
  for (int e = 0; e < classes; ++e)
    if (subjects_per_class[e].size() < 2)
      throw Error("expression '" + std::string(kAllExpressions[e + 1]) + "' needs scans of at least 2 subjects, found " +
                  std::to_string(subjects_per_class[e].size()));
  for (Eigen::Index s = 0; s < subjects; ++s)
    if (!data.neutral_vertices.row(s).allFinite())
      throw Error("subject " + subject_name(static_cast<int>(s)) + ": neutral has NaN or infinite coordinates");

  report(options.progress, 0.0, "displacements");
  RowMatrixXf displacements(n, dims);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!data.expression_vertices.row(i).allFinite())
      throw Error("subject " + subject_name(data.subject_of[i]) + ", expression '" +
                  kAllExpressions[data.expression_of[i] + 1] + "': NaN or infinite coordinates");
    displacements.row(i) = data.expression_vertices.row(i) - data.neutral_vertices.row(data.subject_of[i]);
  }

  Model model;
  model.vertex_count = static_cast<int>(dims / 3);
  for (int e = 0; e < classes; ++e) model.expressions.push_back(kAllExpressions[e + 1]);
  for (int s : used_subjects) model.subjects.push_back(subject_name(s));
  model.samples_per_expression.assign(classes, 0);
  for (int e : data.expression_of) ++model.samples_per_expression[e];
  model.method = options.transfer.method;

  model.template_vertices = Eigen::Map<const RowMatrixX3f>(
      RowMatrixXf(data.neutral_vertices.colwise().mean()).data(), model.vertex_count, 3);
  report(options.progress, 0.05, "PCA");
  model.pca = fit_pca(displacements, options.pca);
  const Eigen::MatrixXd features = model.pca.project(displacements);

  auto sub_progress = [&](double lo, double hi) -> ProgressFn {
    if (!options.progress) return {};
    return [&, lo, hi](double f, const std::string& what) { options.progress(lo + (hi - lo) * f, what); };
  };
  model.transfer = fit_transfer_vectors(features, data.expression_of, data.subject_of, classes,
                                        options.transfer, sub_progress(0.15, 0.7));
  report(options.progress, 0.7, "classifier");
  model.classifier = fit_classifier(features, data.expression_of, data.subject_of, classes,
                                    options.transfer.folds);
  report(options.progress, 1.0, "model built");
  return model;
}

}  // namespace hyojo

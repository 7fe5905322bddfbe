// The Hyojo expression model: PCA of expression displacements, a transfer vector per expression,
// and a classifier. Built from a database in one topology; generates expressions for new faces.
#pragma once
#include <string>
#include <vector>

#include "hyojo/model/classifier.hpp"
#include "hyojo/model/easing.hpp"
#include "hyojo/model/pca.hpp"
#include "hyojo/model/transfer_vectors.hpp"

namespace hyojo {

struct BuildOptions {
  PcaOptions pca;
  TransferOptions transfer;
  ProgressFn progress;
};

// The training set: expression meshes and each subject's neutral, flattened to 3V floats per row.
struct TrainingSet {
  Eigen::Ref<const RowMatrixXf> expression_vertices;  // n x 3V
  Eigen::Ref<const RowMatrixXf> neutral_vertices;     // subjects x 3V
  std::vector<int> subject_of;                        // n: row of neutral_vertices
  std::vector<int> expression_of;                     // n: index into Model::expressions
  std::vector<std::string> subject_names;             // for messages and the model summary
};

struct Model {
  int vertex_count = 0;
  std::vector<std::string> expressions;  // the seven learnt ones, in kAllExpressions order
  std::vector<std::string> subjects;
  std::vector<int> samples_per_expression;
  TransferMethod method = TransferMethod::SvmRbf;
  Pca pca;                               // over displacements: mean = S-bar, basis = U
  std::vector<TransferVector> transfer;  // one per expression
  ExpressionClassifier classifier;
  // Template data, carried so outputs can be written as meshes and new faces registered: the
  // database's mean neutral face (V x 3, the model's frame), its polygons and landmarks.
  RowMatrixX3f template_vertices;
  std::vector<int> face_offsets{0}, face_indices;
  std::vector<std::string> landmark_names;
  RowMatrixX3f landmark_positions;

  int expression_id(const std::string& name) const;  // -1 for "neutral"; throws when unknown

  // D(expr, q) = S-bar + U (f-bar + offset(q)): the displacement from neutral (3V).
  Eigen::VectorXf target_displacement(const std::string& expression, double q) const;
  // The K PCA coefficients of D(expr, q) beyond the mean: f-bar + offset(q) (expression: an index).
  Eigen::VectorXf target_coefficients(int expression, double q) const;
  // out += D(expr, q), without temporaries: the hot path of generation and live sliders.
  void add_target_displacement(const std::string& expression, double q, Eigen::Ref<Eigen::VectorXf> out) const;
  // The displacement at progress p in [0, 1] of the way from neutral to D(expr, q):
  // p (S-bar + U f-bar) + U offset(p q). Linear methods give p * D; RBF follows its curved path.
  Eigen::VectorXf displacement_at(const std::string& expression, double q, double p) const;
  // Frames 0..F of neutral -> expression (F+1 rows of 3V).
  RowMatrixXf sequence(const Eigen::Ref<const Eigen::VectorXf>& neutral, const std::string& expression,
                       double q, int frames, Easing easing, double a) const;
  // Frames 0..F of one expression into the next (vowel to vowel): D_from + s(i/F) (D_to - D_from).
  RowMatrixXf transition(const Eigen::Ref<const Eigen::VectorXf>& neutral, const std::string& from,
                         double q_from, const std::string& to, double q_to, int frames, Easing easing,
                         double a) const;
  // Probability of each expression for a displacement (3V) from the subject's neutral.
  Eigen::VectorXd classify(const Eigen::Ref<const Eigen::VectorXf>& displacement) const;
};

Model build_model(const TrainingSet& data, const BuildOptions& options);

// out[0, dims) += mean + sum_k c_k basis_k (basis: k_count rows of dims floats), one pass over out
// blocked so a block stays in L1 across the rows; compiled for AVX2+FMA too, picked at run time.
void add_mean_and_combination(const float* mean, const float* basis, const float* c, Eigen::Index k_count,
                              float* out, Eigen::Index dims);

}  // namespace hyojo

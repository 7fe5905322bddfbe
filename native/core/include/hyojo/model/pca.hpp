// Principal component analysis of displacement vectors (paper eq. 1).
#pragma once
#include "hyojo/types.hpp"

namespace hyojo {

struct PcaOptions {
  int components = 0;             // > 0: keep exactly this many (capped at rank)
  double variance = 0.98;         // else: smallest K whose explained variance reaches this
};

struct Pca {
  Eigen::VectorXf mean;                // D: the mean sample, S-bar
  RowMatrixXf basis;                   // K x D, orthonormal rows U_k
  Eigen::VectorXd variances;           // K: variance along each component
  double total_variance = 0.0;         // sum over all components, for explained ratios
  double explained() const { return total_variance > 0 ? variances.sum() / total_variance : 1.0; }

  // f = U (x - mean) for each row of x (n x D) -> n x K.
  Eigen::MatrixXd project(const Eigen::Ref<const RowMatrixXf>& samples) const;
  // mean + U^T f -> D.
  Eigen::VectorXf reconstruct(const Eigen::Ref<const Eigen::VectorXd>& coefficients) const;
};

// Fits the PCA of the rows of `samples` (n x D). Uses the snapshot method (eigenvectors of the
// n x n Gram matrix) when n < D, the D x D covariance otherwise. Needs n >= 2.
Pca fit_pca(const Eigen::Ref<const RowMatrixXf>& samples, const PcaOptions& options);

}  // namespace hyojo

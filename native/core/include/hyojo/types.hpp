// Matrix aliases shared by the core. Row-major so numpy (C order) arrays map without copies.
#pragma once
#include <Eigen/Dense>
#include <functional>
#include <string>

namespace hyojo {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixX3f = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrixXi = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Long work reports (fraction 0..1, what it is doing). Empty means silent.
using ProgressFn = std::function<void(double, const std::string&)>;

inline void report(const ProgressFn& progress, double fraction, const std::string& what) {
  if (progress) progress(fraction, what);
}

}  // namespace hyojo

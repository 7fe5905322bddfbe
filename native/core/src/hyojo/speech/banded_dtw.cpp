#include "hyojo/speech/banded_dtw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "hyojo/error.hpp"

namespace hyojo::speech {
namespace {

// Per row i of a, the columns [lo[i], hi[i]] of b that may be paired with it.
struct Band {
  std::vector<int> lo, hi;
};

Eigen::MatrixXf halve(const Eigen::MatrixXf& x) {
  const Eigen::Index n = (x.rows() + 1) / 2;
  Eigen::MatrixXf out(n, x.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    if (2 * i + 1 < x.rows()) out.row(i) = 0.5f * (x.row(2 * i) + x.row(2 * i + 1));
    else out.row(i) = x.row(2 * i);
  }
  return out;
}

Band full_band(int n, int m) { return {std::vector<int>(n, 0), std::vector<int>(n, m - 1)}; }

// The coarse path, doubled and widened by `radius`, as a band at the finer level.
Band project(const std::vector<std::pair<int, int>>& coarse, int n, int m, int radius) {
  Band band{std::vector<int>(n, m), std::vector<int>(n, -1)};
  for (const auto& [i, j] : coarse) {
    for (int di = 0; di < 2; ++di) {
      const int r = 2 * i + di;
      if (r >= n) continue;
      band.lo[r] = std::min(band.lo[r], 2 * j - radius);
      band.hi[r] = std::max(band.hi[r], 2 * j + 1 + radius);
    }
  }
  const Band along_path = band;
  for (int r = 0; r < n; ++r) {
    for (int d = -radius; d <= radius; ++d) {  // widen along rows too, so the band is a neighbourhood
      const int q = std::clamp(r + d, 0, n - 1);
      band.lo[r] = std::min(band.lo[r], along_path.lo[q]);
      band.hi[r] = std::max(band.hi[r], along_path.hi[q]);
    }
  }
  for (int r = 0; r < n; ++r) {
    band.lo[r] = std::clamp(band.lo[r], 0, m - 1);
    band.hi[r] = std::clamp(band.hi[r], band.lo[r], m - 1);
  }
  // Monotone edges, so every row's band meets the next one's and a path can always pass.
  for (int r = 1; r < n; ++r) band.lo[r] = std::max(band.lo[r], band.lo[r - 1]);
  for (int r = n - 2; r >= 0; --r) band.hi[r] = std::min(band.hi[r], band.hi[r + 1]);
  for (int r = 1; r < n; ++r) band.lo[r] = std::min(band.lo[r], band.hi[r - 1] + 1);
  band.lo[0] = 0;
  band.hi[n - 1] = m - 1;
  return band;
}

DtwPath dtw_in_band(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b, const Band& band) {
  const int n = int(a.rows());
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<size_t> offset(n + 1, 0);
  for (int i = 0; i < n; ++i) offset[i + 1] = offset[i] + size_t(band.hi[i] - band.lo[i] + 1);
  std::vector<float> cost(offset[n]);
  std::vector<uint8_t> from(offset[n]);  // 0 diagonal, 1 from the row above, 2 from the left
  auto cell = [&](int i, int j) -> float {
    if (i < 0 || j < band.lo[i] || j > band.hi[i]) return kInf;
    return cost[offset[i] + size_t(j - band.lo[i])];
  };
  for (int i = 0; i < n; ++i) {
    for (int j = band.lo[i]; j <= band.hi[i]; ++j) {
      const float d = (a.row(i) - b.row(j)).norm();
      float best = 0.0f;
      uint8_t step = 0;
      if (i > 0 || j > 0) {
        const float diag = cell(i - 1, j - 1), up = cell(i - 1, j), left = j > band.lo[i] ? cell(i, j - 1) : kInf;
        best = diag, step = 0;
        if (up < best) best = up, step = 1;
        if (left < best) best = left, step = 2;
      }
      cost[offset[i] + size_t(j - band.lo[i])] = d + best;
      from[offset[i] + size_t(j - band.lo[i])] = step;
    }
  }
  DtwPath path;
  path.cells = offset[n];
  const float total = cell(n - 1, int(b.rows()) - 1);
  if (!std::isfinite(total)) throw Error("time warping found no path through its band");
  for (int i = n - 1, j = int(b.rows()) - 1;;) {
    path.steps.emplace_back(i, j);
    if (i == 0 && j == 0) break;
    const uint8_t step = from[offset[i] + size_t(j - band.lo[i])];
    if (step == 0) --i, --j;
    else if (step == 1) --i;
    else --j;
  }
  std::reverse(path.steps.begin(), path.steps.end());
  path.mean_cost = total / path.steps.size();
  return path;
}

}  // namespace

DtwPath banded_dtw(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b, int radius, int full_size) {
  if (a.rows() == 0 || b.rows() == 0) throw Error("time warping needs two non-empty sequences");
  if (a.cols() != b.cols()) throw Error("time warping needs features of the same size");
  const int n = int(a.rows()), m = int(b.rows());
  if (n <= full_size || m <= full_size || radius <= 0) return dtw_in_band(a, b, full_band(n, m));
  const DtwPath coarse = banded_dtw(halve(a), halve(b), radius, full_size);
  DtwPath fine = dtw_in_band(a, b, project(coarse.steps, n, m, radius));
  fine.cells += coarse.cells;
  return fine;
}

}  // namespace hyojo::speech

// Dynamic time warping in a band: the cheapest monotone pairing of two feature sequences,
// computed coarse to fine so memory and time grow with length x band, not length squared.
#pragma once
#include <Eigen/Core>

#include <utility>
#include <vector>

namespace hyojo::speech {

struct DtwPath {
  std::vector<std::pair<int, int>> steps;  // (row of a, row of b) from (0, 0) to (n-1, m-1)
  double mean_cost = 0.0;                  // mean Euclidean distance along the path
  size_t cells = 0;                        // cells evaluated (memory and time are proportional)
};

// Aligns the rows of `a` (n x d) and `b` (m x d). Each level halves both sequences, aligns the
// halves, and refines within `radius` frames of the coarse path (FastDTW, Salvador & Chan 2007);
// sequences of up to `full_size` frames are aligned in full.
DtwPath banded_dtw(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b, int radius = 24, int full_size = 200);

}  // namespace hyojo::speech

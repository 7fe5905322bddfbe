// The registration's work frame (the scan's landmark frame, in centimetres) and the landmarks
// the template and the scan share, placed in it.
#pragma once
#include <string>
#include <vector>

#include "hyojo/mesh/landmarks.hpp"
#include "hyojo/scan/transform.hpp"
#include "hyojo/types.hpp"

namespace hyojo::registration {

// Both faces go into the scan's normalised frame (the template also into the scan's units), then
// into the work frame: the same frame scaled to centimetres, which the option lengths and the
// stiffness assume.
struct WorkFrame {
  std::string template_units, scan_units;  // given, declared by the landmarks, or detected
  Similarity template_to_normalized, scan_to_normalized;
  double work_per_normalized = 1.0;        // work frame = this * normalised frame
  Similarity template_to_work, scan_to_work;
};

// Units "" are taken from the landmarks (declared, else detected from the inter-pupil distance).
WorkFrame work_frame(const Landmarks& template_landmarks, const Landmarks& scan_landmarks,
                     const std::string& template_units, const std::string& scan_units, double scale_to_ipd);

// The landmarks named in both files (less `ignore`), in the work frame, each carried by its
// nearest vertex of the template.
struct LandmarkPairs {
  RowMatrixXd on_template, on_scan;  // one row per shared landmark
  std::vector<int> vertex;           // the template vertex that carries it
  int size() const { return static_cast<int>(vertex.size()); }
};

// `template_vertices`: the template in the work frame. Throws when fewer than 4 are shared.
LandmarkPairs pair_landmarks(const Landmarks& template_landmarks, const Landmarks& scan_landmarks,
                             const WorkFrame& frame, const RowMatrixXd& template_vertices,
                             const std::vector<std::string>& ignore);

}  // namespace hyojo::registration

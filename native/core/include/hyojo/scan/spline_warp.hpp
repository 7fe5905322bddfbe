// The coarse warp of a registration: a thin-plate spline in space that takes the template's
// landmarks onto the scan's.
#pragma once
#include <vector>

#include "hyojo/scan/transform.hpp"
#include "hyojo/types.hpp"

namespace hyojo::registration {

// The rows of the landmark pairs the spline can use (work frame, centimetres). Landmarks defined
// as the same template point (subnasale is lm33) would make the spline singular, so repeats are
// left out. With `leave_folds_to_surface`, so are landmarks close together on the template that
// the scan pulls far apart (inner lips of a closed template on an open mouth): they would fold
// space around them, and the surface warp can take them instead.
std::vector<Eigen::Index> spline_landmarks(const RowMatrixXd& on_template, const RowMatrixXd& on_scan,
                                           bool leave_folds_to_surface);

// Warps `vertices` and the template's landmarks by the spline through spline_landmarks();
// `regularization` in work units (0: interpolate).
WarpedShape spline_warp(const RowMatrixXd& vertices, const RowMatrixXd& on_template, const RowMatrixXd& on_scan,
                        double regularization, bool leave_folds_to_surface);

}  // namespace hyojo::registration

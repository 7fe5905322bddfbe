// The work frame of a registration and the landmark pairs placed in it.
#include "hyojo/scan/frame.hpp"

#include <algorithm>

#include "hyojo/error.hpp"

namespace hyojo::registration {

namespace {

std::string units_of(const std::string& given, const Landmarks& lm, const std::string& what) {
  if (!given.empty()) return given;
  if (!lm.units.empty()) return lm.units;
  return detect_units(lm, what);
}

}  // namespace

WorkFrame work_frame(const Landmarks& tlm, const Landmarks& slm, const std::string& template_units,
                     const std::string& scan_units, double scale_to_ipd) {
  WorkFrame f;
  f.template_units = units_of(template_units, tlm, "template landmarks");
  f.scan_units = units_of(scan_units, slm, "scan landmarks");
  const double kt = cm_per_unit(f.template_units, "template"), ks = cm_per_unit(f.scan_units, "scan");
  f.scan_to_normalized = normalization_transform(slm, "scan landmarks", scale_to_ipd);
  f.template_to_normalized = normalization_transform(tlm, "template landmarks", scale_to_ipd);
  if (!(scale_to_ipd > 0)) f.template_to_normalized.s = kt / ks;
  f.template_to_normalized.t =
      -f.template_to_normalized.s * (f.template_to_normalized.R * tlm.point("glabella", "template landmarks"));
  f.work_per_normalized = ks / f.scan_to_normalized.s;
  Similarity to_work;
  to_work.s = f.work_per_normalized;
  f.template_to_work = f.template_to_normalized.then(to_work);
  f.scan_to_work = f.scan_to_normalized.then(to_work);
  return f;
}

LandmarkPairs pair_landmarks(const Landmarks& tlm, const Landmarks& slm, const WorkFrame& frame,
                             const RowMatrixXd& template_vertices, const std::vector<std::string>& ignore) {
  std::vector<int> ti, si;
  for (int k = 0; k < tlm.size(); ++k) {
    if (std::find(ignore.begin(), ignore.end(), tlm.names[k]) != ignore.end()) continue;
    const int j = slm.find(tlm.names[k]);
    if (j >= 0) {
      ti.push_back(k);
      si.push_back(j);
    }
  }
  if (ti.size() < 4)
    throw Error("scan landmarks: only " + std::to_string(ti.size()) + " landmarks are shared with the template (need 4)");
  LandmarkPairs p;
  p.on_template.resize(ti.size(), 3);
  p.on_scan.resize(ti.size(), 3);
  p.vertex.resize(ti.size());
  for (size_t k = 0; k < ti.size(); ++k) {
    const Eigen::Vector3d t = tlm.points.row(ti[k]).transpose().cast<double>();
    const Eigen::Vector3d s = slm.points.row(si[k]).transpose().cast<double>();
    p.on_template.row(k) = frame.template_to_work.apply(t).transpose();
    p.on_scan.row(k) = frame.scan_to_work.apply(s).transpose();
    Eigen::Index best = 0;
    (template_vertices.rowwise() - p.on_template.row(k)).rowwise().squaredNorm().minCoeff(&best);
    p.vertex[k] = static_cast<int>(best);
  }
  return p;
}

}  // namespace hyojo::registration

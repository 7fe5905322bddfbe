// Named 3D landmarks of a face (template or scan) and their readers: JSON, MeshLab .pp, CSV.
#pragma once
#include <string>
#include <vector>

#include "hyojo/types.hpp"

namespace hyojo {

struct Landmarks {
  std::vector<std::string> names;
  RowMatrixX3f points;         // one row per name
  std::string units;           // "cm" or "mm"
  bool units_declared = false; // true when the file said so, false when detected from the face size

  int size() const { return static_cast<int>(names.size()); }
  // Row of `name`, or -1.
  int find(const std::string& name) const;
  // The point called `name`; throws hyojo::Error naming `what` and the landmark when it is absent.
  Eigen::Vector3d point(const std::string& name, const std::string& what) const;
};

// Reads by extension: .json ({"units": "cm"|"mm", "points": {name: [x, y, z]}}), .pp (MeshLab
// picked points XML) or .csv (name,x,y,z; an optional header line). Units missing from the file
// are detected from the inter-pupil distance. Throws hyojo::Error naming the file at fault.
Landmarks read_landmarks(const std::string& path);
Landmarks parse_landmarks_json(const std::string& text, const std::string& what);
Landmarks parse_landmarks_pp(const std::string& text, const std::string& what);
Landmarks parse_landmarks_csv(const std::string& text, const std::string& what);

// "cm" or "mm" from the distance between pupil_right and pupil_left (about 6 cm on an adult):
// needs both pupils; throws when the distance fits neither.
std::string detect_units(const Landmarks& landmarks, const std::string& what);

// Centimetres per unit: 1 for "cm", 0.1 for "mm"; throws for anything else.
double cm_per_unit(const std::string& units, const std::string& what);

// Checks names are unique and non-empty and points finite; `what` names the source.
void validate_landmarks(const Landmarks& landmarks, const std::string& what);

}  // namespace hyojo

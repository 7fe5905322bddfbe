// The body of a PLY file checked against its header before OpenMesh parses it: OpenMesh trusts
// every list count it reads (a damaged one makes it allocate gigabytes, then throw bad_alloc) and
// repeats the last values it read past the end of a cut body.
#pragma once
#include <istream>
#include <string>

#include "hyojo/mesh/ply_header.hpp"

namespace hyojo {

// Reads `body` (positioned just after the header) row by row as `header` declares them.
// ASCII: one line per row (blank lines are skipped), every word a number of its property's kind,
// every list's count a non-negative integer followed by that many values on the same line.
// Binary: every list's count non-negative and its values within the file.
// Throws hyojo::Error naming `what`, the element and the row (and the line for ASCII).
void check_ply_body(std::istream& body, const PlyHeader& header, const std::string& what);

}  // namespace hyojo

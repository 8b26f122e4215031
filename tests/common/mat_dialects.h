// The generator of the .mat examples of datasets/dialects (docs/file_formats.md): canonical.csv's
// ball-levitator log written by libmatio as MATLAB writes such logs, in the three file versions.
#pragma once

#include <string>
#include <vector>

namespace maglev::testing {

// Writes into `dir`, from `canonical_csv` (t, r, y, u, i):
//   ball_vectors_v4.mat  named vectors t, r, y, u, i (MAT v4, as `save -v4`);
//   ball_matrix_v5.mat   one 251x4 matrix `result` = [r in mm, y, u, i in mA], no time vector
//                        (MAT v5, compressed, as `save -v7`): read with --sample-time 0.01;
//   ball_struct_v73.mat  a struct `data` with fields t, r, y, u, i (MAT v7.3, HDF5).
// Returns the paths written. std::runtime_error if libmatio cannot write one.
std::vector<std::string> WriteMatDialects(const std::string& canonical_csv, const std::string& dir);

}  // namespace maglev::testing

#include "common/mat_dialects.h"

#include <matio.h>

#include <stdexcept>

#include "io/csv.h"

namespace maglev::testing {
namespace {

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("libmatio: cannot write " + what);
}

matvar_t* Vector(const char* name, std::vector<double>& v) {
  size_t dims[2] = {v.size(), 1};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, v.data(), MAT_F_DONT_COPY_DATA);
}

}  // namespace

std::vector<std::string> WriteMatDialects(const std::string& canonical_csv, const std::string& dir) {
  const CsvTable c = ReadCsv(canonical_csv);
  std::vector<std::vector<double>> col = c.columns;  // t, r, y, u, i
  const char* names[5] = {"t", "r", "y", "u", "i"};
  std::vector<std::string> written;

  const std::string v4 = dir + "/ball_vectors_v4.mat";
  mat_t* mat = Mat_CreateVer(v4.c_str(), nullptr, MAT_FT_MAT4);
  Check(mat != nullptr, v4);
  for (size_t k = 0; k < 5; ++k) {
    matvar_t* v = Vector(names[k], col[k]);
    Check(v && Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) == 0, v4);
    Mat_VarFree(v);
  }
  Mat_Close(mat);
  written.push_back(v4);

  const std::string v5 = dir + "/ball_matrix_v5.mat";
  const size_t n = c.rows();
  std::vector<double> result(4 * n);  // column-major: [r mm, y, u, i mA]
  for (size_t r = 0; r < n; ++r) {
    result[r] = col[1][r] * 1e3;
    result[n + r] = col[2][r];
    result[2 * n + r] = col[3][r];
    result[3 * n + r] = col[4][r] * 1e3;
  }
  mat = Mat_CreateVer(v5.c_str(), "MATLAB 5.0 MAT-file, written by maglev's dialect generator", MAT_FT_MAT5);
  Check(mat != nullptr, v5);
  size_t dims[2] = {n, 4};
  matvar_t* m = Mat_VarCreate("result", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, result.data(), MAT_F_DONT_COPY_DATA);
  Check(m && Mat_VarWrite(mat, m, MAT_COMPRESSION_ZLIB) == 0, v5);
  Mat_VarFree(m);
  Mat_Close(mat);
  written.push_back(v5);

  const std::string v73 = dir + "/ball_struct_v73.mat";
  mat = Mat_CreateVer(v73.c_str(), nullptr, MAT_FT_MAT73);
  Check(mat != nullptr, v73 + " (libmatio built without HDF5?)");
  size_t one[2] = {1, 1};
  const char* fields[6] = {"t", "r", "y", "u", "i", nullptr};
  matvar_t* s = Mat_VarCreateStruct2("data", 2, one, fields);
  Check(s != nullptr, v73);
  for (size_t k = 0; k < 5; ++k) {
    size_t d[2] = {n, 1};
    matvar_t* f = Mat_VarCreate(names[k], MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d, col[k].data(), 0);  // copied
    Check(f != nullptr, v73);
    Mat_VarSetStructFieldByName(s, names[k], 0, f);  // the struct owns it
  }
  Check(Mat_VarWrite(mat, s, MAT_COMPRESSION_NONE) == 0, v73);
  Mat_VarFree(s);
  Mat_Close(mat);
  written.push_back(v73);
  return written;
}

}  // namespace maglev::testing

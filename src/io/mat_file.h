// MATLAB .mat files (v4, v5 and v7.3, through libmatio) as a table of columns: each numeric
// real vector variable is a column by its name ("t", "z"), each matrix variable a column per
// channel ("result[1]", "result[2]", ...: the longer dimension is the samples), each field of
// a scalar struct a column by its dotted name ("data.z", "run.daq.v"). NaN is "not sampled".
#pragma once

#include <string>
#include <vector>

#include "io/csv.h"

namespace maglev {

// Whether `path` is a .mat file: its extension, or a MAT v5/v7.3 header.
bool IsMatFile(const std::string& path);

// The columns of `path` of one length: that of the first of `wanted` (names matched ignoring
// case) the file holds, else the most common one; columns of another length are left out with
// a note. Rows are named "row k" in messages (CsvTable::row_word). InputError naming the file
// for one libmatio cannot read, a file with no numeric variable, a `wanted` column of another
// length than the table's, or an infinite value (naming the row and the column).
CsvTable ReadMatTable(const std::string& path, const std::vector<std::string>& wanted);

}  // namespace maglev

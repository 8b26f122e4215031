// LabVIEW measurement files (.lvm, "LabVIEW Measurement" text): a file header block and one or
// more segments, each with its own header block (Channels, X0, Delta_X, Y_Unit_Label, ...,
// ***End_of_Header***), a row of channel names (X_Value, ..., Comment) and its data rows; the
// file header's Separator (Tab, Comma) and Decimal_Separator, and X_Columns: One (an X_Value
// column first: t), No (t = X0 + k Delta_X) or Multi (an X column before each channel).
#pragma once

#include <string>

#include "io/csv.h"

namespace maglev {

// Whether `path` is a LabVIEW measurement file: its extension, or its first line.
bool IsLvmFile(const std::string& path);

// The number of segments of `path`. InputError naming the file and line for one that is not
// a LabVIEW measurement file or whose header block does not end.
size_t LvmSegmentCount(const std::string& path);

// Segment `segment` (1-based) of `path` as a table: its X column named t (header X_Value), its
// channels by the names of its names row, their units from Y_Unit_Label where it gives one
// ParseUnit knows. `dialect` gives the encoding and thousands separator; the delimiter and
// decimal mark are the file's. InputError naming the file and the line as ReadCsv, and for a
// segment that does not exist.
CsvTable ReadLvmSegment(const std::string& path, size_t segment, const CsvDialect& dialect);

}  // namespace maglev

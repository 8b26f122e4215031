// Each input reader of maglev, called as its command calls it, with a check that everything it
// read is finite. Shared by the seeded mutation test and the fuzz harnesses (docs/fuzzing.md).
#pragma once

#include <functional>
#include <string>

namespace maglev::fuzz {

// Reads the file at `path`; returns "" if everything it read is finite, else what is not.
// Throws what the reader throws (InputError for bad input).
using Reader = std::function<std::string(const std::string& path)>;

std::string ReadRingModel(const std::string& path);   // LoadRingModel, then LoadRig
std::string ReadLcModel(const std::string& path);     // LoadTunedLcModel, then LoadRig
std::string ReadAnyModel(const std::string& path);    // LoadRig, whichever system the file names
std::string ReadGeometry(const std::string& path);    // LoadGeometry
std::string ReadRingTrace(const std::string& path);   // ReadTrace for the ring
std::string ReadLcTrace(const std::string& path);     // ReadTrace for the tuned-LC rig
// ReadTrace for the ball levitator as datasets/dialects' command lines read its files: a
// headerless text log by position (t=1,...,i=5), a LabVIEW .lvm by its channel names, and a
// .mat file whichever way it holds the columns (vectors; struct data.*; matrix result[k] with
// --sample-time 0.01), the first layout whose columns the file has.
std::string ReadHeaderlessTrace(const std::string& path);
std::string ReadLvmTrace(const std::string& path);
std::string ReadMatTrace(const std::string& path);
// A two-column curve as `maglev fit` reads it (heights: V_rms and z; M(z): z and M).
Reader CurveReader(const std::string& x, const std::string& y);
std::string ReadResultsJson(const std::string& path);  // reports::LoadResultFile, its quantities
std::string ReadBaselineJson(const std::string& path); // ReadBaseline
std::string ReadTolerances(const std::string& path);   // Tolerances::LoadOverrides

}  // namespace maglev::fuzz

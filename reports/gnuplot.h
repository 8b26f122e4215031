// The one boundary to gnuplot: run it on a script and take its SVG output.
#pragma once

#include <string>

namespace maglev::reports {

// Runs `gnuplot` (found on PATH) with `script` on its standard input, after a preamble that
// selects the SVG terminal (`width` x `height` px, sans font, no enhanced text) and a
// temporary output file. Returns the SVG element with the XML prolog removed and every id
// (and reference to one) prefixed with `id_prefix`, so several plots can share a document.
// SolverError if gnuplot is not installed, exits with an error, or writes no SVG; the message
// gives gnuplot's own diagnostics.
std::string RunGnuplotSvg(const std::string& script, int width, int height,
                          const std::string& id_prefix);

}  // namespace maglev::reports

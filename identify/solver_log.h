// Ceres writes an ERROR line to stderr through glog when a fit's first evaluation fails ("Terminating:
// Residual and Jacobian evaluation failed."), even when its logging is SILENT. maglev reports every
// start's termination in its own results, so programs (the command line, the Python module) raise
// glog's threshold to FATAL once at start-up; a library user who logs with glog keeps its settings.
#pragma once

namespace maglev::identify {

void QuietSolverLog();

}  // namespace maglev::identify

#include "identify/solver_log.h"

#include <glog/logging.h>

namespace maglev::identify {

void QuietSolverLog() { FLAGS_minloglevel = google::GLOG_FATAL; }

}  // namespace maglev::identify

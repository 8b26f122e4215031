#include "reports/gnuplot.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"

extern char** environ;

namespace maglev::reports {
namespace {

namespace fs = std::filesystem;

// A private temporary directory, removed with everything in it.
class ScratchDir {
 public:
  ScratchDir() {
    std::string templ = (fs::temp_directory_path() / "maglev-gnuplot-XXXXXX").string();
    if (!mkdtemp(templ.data()))
      throw SolverError("gnuplot: cannot create a temporary directory: " + std::string(std::strerror(errno)));
    path_ = templ;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string File(const char* name) const { return (fs::path(path_) / name).string(); }

 private:
  std::string path_;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void ReplaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

// Runs gnuplot with stdin from `script_path`, stdout and stderr to `log_path`; the exit status.
int Spawn(const std::string& script_path, const std::string& log_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, script_path.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  char name[] = "gnuplot";
  char* argv[] = {name, nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc == ENOENT)
    throw SolverError("gnuplot is not installed (not found on PATH); the report draws its plots "
                      "with it: apt-get install gnuplot-nox (scripts/setup.sh does)");
  if (rc != 0) throw SolverError("gnuplot could not be started: " + std::string(std::strerror(rc)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw SolverError("gnuplot: waitpid failed: " + std::string(std::strerror(errno)));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

std::string RunGnuplotSvg(const std::string& script, int width, int height,
                          const std::string& id_prefix) {
  ScratchDir dir;
  const std::string script_path = dir.File("plot.gp"), svg_path = dir.File("plot.svg"),
                    log_path = dir.File("gnuplot.log");
  {
    std::ofstream out(script_path);
    out << "set terminal svg size " << width << "," << height
        << " font 'sans,11' noenhanced background '#ffffff'\n"
        << "set output '" << svg_path << "'\n"
        << script << "\nunset output\n";
    if (!out) throw SolverError("gnuplot: cannot write the script to " + script_path);
  }
  const int status = Spawn(script_path, log_path);
  const std::string log = ReadAll(log_path);
  std::string svg = ReadAll(svg_path);
  if (status != 0 || svg.find("</svg>") == std::string::npos)
    throw SolverError("gnuplot failed (exit status " + std::to_string(status) + "): " +
                      (log.empty() ? std::string("no diagnostics") : log));
  const size_t start = svg.find("<svg");
  svg.erase(0, start);
  ReplaceAll(svg, "id='", "id='" + id_prefix);
  ReplaceAll(svg, "id=\"", "id=\"" + id_prefix);
  ReplaceAll(svg, "href='#", "href='#" + id_prefix);
  ReplaceAll(svg, "href=\"#", "href=\"#" + id_prefix);
  ReplaceAll(svg, "url(#", "url(#" + id_prefix);
  return svg;
}

}  // namespace maglev::reports

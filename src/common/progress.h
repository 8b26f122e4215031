// A one-line progress indicator on stderr, shown only when stderr is a terminal.
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace maglev {

class Progress {
 public:
  // `label` is printed before the bar, e.g. "simulate". Disabled when stderr is not a tty,
  // or when `enabled` is false.
  explicit Progress(std::string label, bool enabled = true);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // fraction in [0, 1]; `detail` is shown after the percentage (e.g. "t = 1.20 s").
  // Redraws at most every 100 ms.
  void Update(double fraction, const std::string& detail = "");
  // Clears the line.
  void Finish();

  // A caller's stop request (the Python module's Ctrl-C): Update calls `interrupted` at most
  // every 100 ms, from the thread that calls Update, and throws Interrupted (common/errors.h)
  // when it returns true, so a long job stops at its next progress report.
  void SetInterruptCheck(std::function<bool()> interrupted);

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_draw_;
  std::function<bool()> interrupted_;
  std::chrono::steady_clock::time_point last_check_;
};

}  // namespace maglev

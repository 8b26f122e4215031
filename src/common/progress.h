// A one-line progress indicator on stderr, shown only when stderr is a terminal.
#pragma once

#include <chrono>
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

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace maglev

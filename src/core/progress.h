// Progress bar on stderr, shown only when stderr is a terminal (quiet when piped).
#pragma once
#include <chrono>
#include <string>

namespace pack {

class Progress {
 public:
  /// `total` units of work; `label` printed before the bar. enabled=false silences it.
  Progress(std::string label, double total, bool enabled = true);
  ~Progress();
  /// Sets the amount done and an optional extra text; redraws at most ~10 times a second.
  void update(double done, const std::string& extra = "");
  void finish();
  static bool stderr_is_terminal();

 private:
  std::string label_;
  double total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace pack

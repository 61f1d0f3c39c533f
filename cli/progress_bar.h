// A progress bar on stderr for work that takes longer than about a second: shown only when stderr is a
// terminal, never when quiet, redrawn at most ten times a second, erased when done.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace normals::cli {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool quiet);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(std::size_t done, std::size_t total);

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace normals::cli

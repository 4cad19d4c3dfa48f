#pragma once
// A one-line progress bar on stderr; the only output this library makes. Apps decide
// enabled = stderrIsTerminal() && !quiet.

#include <chrono>
#include <cstddef>
#include <string>

namespace pm::io {

bool stderrIsTerminal();

class ProgressBar {
 public:
  // Does nothing at all when !enabled. total == 0 means "unknown" (no percent, no ETA).
  ProgressBar(std::string label, std::size_t total, bool enabled);
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  ~ProgressBar();  // calls finish()

  // Redraws at most ~10 times per second (and always when done reaches total).
  void update(std::size_t done);
  // Draws the final state and ends the line; idempotent.
  void finish();

  // The line update() would draw, without "\r"; public so tests can check the format.
  std::string render(std::size_t done, double elapsed_s) const;

 private:
  using Clock = std::chrono::steady_clock;
  void draw(std::size_t done);

  std::string label_;
  std::size_t total_;
  bool enabled_;
  bool finished_ = false;
  std::size_t done_ = 0;
  std::size_t last_width_ = 0;
  Clock::time_point start_;
  Clock::time_point last_draw_;
  bool drawn_ = false;
  std::size_t drawn_done_ = 0;
};

}  // namespace pm::io

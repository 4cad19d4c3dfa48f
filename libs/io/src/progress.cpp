#include "pm/io/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pm::io {
namespace {

constexpr auto kRedrawPeriod = std::chrono::milliseconds(100);  // ~10 redraws per second
constexpr int kBarWidth = 24;

std::string clock(double seconds) {
  // Non-negative and finite below (a NaN would make lround undefined): rounded to the second.
  const long s = !(seconds > 0.0) ? 0 : std::lround(std::min(seconds, 1e9));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

}  // namespace

bool stderrIsTerminal() { return ::isatty(::fileno(stderr)) == 1; }

ProgressBar::ProgressBar(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled), start_(Clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

std::string ProgressBar::render(std::size_t done, double elapsed_s) const {
  std::string line = label_;
  char buf[128];
  if (total_ > 0) {
    const std::size_t shown = std::min(done, total_);
    const double frac = static_cast<double>(shown) / static_cast<double>(total_);
    const int filled = static_cast<int>(frac * kBarWidth);
    std::string bar(kBarWidth, ' ');
    std::fill(bar.begin(), bar.begin() + filled, '=');
    if (filled < kBarWidth) bar[filled] = '>';
    std::snprintf(buf, sizeof buf, " %3d%% [%s] %zu/%zu", static_cast<int>(frac * 100.0),
                  bar.c_str(), done, total_);
    line += buf;
    line += "  elapsed " + clock(elapsed_s);
    if (shown > 0 && shown < total_) {
      line += "  ETA " + clock(elapsed_s / frac - elapsed_s);
    } else if (shown == total_) {
      line += "  ETA 0:00";
    } else {
      line += "  ETA --:--";
    }
  } else {
    std::snprintf(buf, sizeof buf, " %zu", done);
    line += buf;
    line += "  elapsed " + clock(elapsed_s);
  }
  return line;
}

void ProgressBar::draw(std::size_t done) {
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string line = render(done, elapsed);
  const std::size_t width = line.size();
  if (width < last_width_) line.append(last_width_ - width, ' ');  // wipe a longer line
  last_width_ = width;
  std::fprintf(stderr, "\r%s", line.c_str());
  std::fflush(stderr);
  last_draw_ = now;
  drawn_done_ = done;
  drawn_ = true;
}

void ProgressBar::update(std::size_t done) {
  if (!enabled_ || finished_) return;
  done_ = done;
  const bool complete = total_ > 0 && done >= total_;
  if (drawn_ && complete && done == drawn_done_) return;
  if (drawn_ && !complete && Clock::now() - last_draw_ < kRedrawPeriod) return;
  draw(done);
}

void ProgressBar::finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  draw(done_);
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace pm::io

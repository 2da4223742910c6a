#include "bounds/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "bounds/clock.h"
#include "bounds/errors.h"

namespace fbv::bounds {

namespace {

std::string Printf(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

}  // namespace

std::string FormatDuration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "?";
  if (seconds < 1.0) return std::to_string(static_cast<long>(seconds * 1000.0)) + "ms";
  const auto total = static_cast<long long>(std::llround(seconds));
  const long long h = total / 3600, m = (total / 60) % 60, s = total % 60;
  char buffer[48];
  if (h > 0) {
    std::snprintf(buffer, sizeof buffer, "%lldh%02lldm", h, m);
  } else if (m > 0) {
    std::snprintf(buffer, sizeof buffer, "%lldm%02llds", m, s);
  } else {
    std::snprintf(buffer, sizeof buffer, "%llds", s);
  }
  return buffer;
}

std::string FormatProgressLine(const ProgressSnapshot& p) {
  std::string line = "[" + (p.context.empty() ? "" : p.context + " | ") + p.phase + "] " +
                     std::to_string(p.done);
  if (p.total > 0) line += "/" + std::to_string(p.total);
  line += " " + p.unit;
  if (p.total > 0) {
    line += " (" + Printf("%.1f", 100.0 * static_cast<double>(p.done) / p.total) + "%)";
  }
  if (p.gap) line += "  gap " + Printf("%.2e", *p.gap);
  line += "  elapsed " + FormatDuration(p.elapsed_seconds);
  std::optional<double> left;
  if (p.total > 0 && p.done > 0 && p.done <= p.total)
    left = p.elapsed_seconds * static_cast<double>(p.total - p.done) / p.done;
  if (p.time_budget_seconds) {
    const double budget_left = std::max(0.0, *p.time_budget_seconds - p.elapsed_seconds);
    left = left ? std::min(*left, budget_left) : budget_left;
  }
  if (left) line += "  ETA " + FormatDuration(*left);
  if (!p.detail.empty()) line += "  " + p.detail;
  return line;
}

Progress::Progress(Options options)
    : min_interval_seconds_(options.min_interval_seconds), sink_(std::move(options.sink)),
      max_width_(options.max_width), cancel_(std::move(options.cancel)),
      cancel_interval_ns_(static_cast<std::int64_t>(options.cancel_interval_seconds * 1e9)) {
  enabled_ = !options.quiet && (options.force || isatty(STDERR_FILENO) == 1);
  if (enabled_ && max_width_ == 0 && !sink_ && isatty(STDERR_FILENO) == 1) {
    winsize ws{};
    if (ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1) max_width_ = ws.ws_col - 1;
  }
  if (!sink_) {
    sink_ = [](std::string_view text) {
      std::fwrite(text.data(), 1, text.size(), stderr);
      std::fflush(stderr);
    };
  }
  start_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { Finish(); }

void Progress::SetPhase(std::string_view phase, std::uint64_t total, std::string_view unit) {
  if (cancel_) CheckCancel();
  if (!enabled_) return;
  {
    std::lock_guard lock(mutex_);
    phase_ = phase;
    unit_ = unit;
    gap_.reset();
    budget_.reset();
    detail_.clear();
    start_ = std::chrono::steady_clock::now();
    done_.store(0, std::memory_order_relaxed);
    total_.store(total, std::memory_order_relaxed);
  }
  // Rate-limited like every other update (a search may start hundreds of short phases a second);
  // only the very first line of the run is printed at once.
  MaybePrint(!printed_once_.load(std::memory_order_relaxed));
}

void Progress::Advance(std::uint64_t n) {
  if (!enabled_) return;
  done_.fetch_add(n, std::memory_order_relaxed);
  MaybePrint(false);
}

void Progress::SetDone(std::uint64_t done) {
  if (cancel_) CheckCancel();
  if (!enabled_) return;
  done_.store(done, std::memory_order_relaxed);
  MaybePrint(false);
}

void Progress::AddTotal(std::uint64_t n) {
  if (!enabled_) return;
  total_.fetch_add(n, std::memory_order_relaxed);
}

void Progress::SetTotal(std::uint64_t total) {
  if (!enabled_) return;
  total_.store(total, std::memory_order_relaxed);
}

void Progress::SetGap(double gap) {
  if (cancel_) CheckCancel();
  if (!enabled_) return;
  {
    std::lock_guard lock(mutex_);
    gap_ = gap;
  }
  MaybePrint(false);
}

void Progress::SetTimeBudget(double seconds) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (std::isfinite(seconds) && seconds >= 0.0) budget_ = seconds;
  else budget_.reset();
}

void Progress::SetContext(std::string_view context) {
  if (cancel_) CheckCancel();
  if (!enabled_) return;
  {
    std::lock_guard lock(mutex_);
    context_ = context;
  }
  MaybePrint(false);
}

void Progress::SetDetail(std::string_view detail) {
  if (!enabled_) return;
  {
    std::lock_guard lock(mutex_);
    detail_ = detail;
  }
  MaybePrint(false);
}

ProgressSnapshot Progress::SnapshotLocked() const {
  ProgressSnapshot s;
  s.context = context_;
  s.detail = detail_;
  s.time_budget_seconds = budget_;
  s.phase = phase_;
  s.unit = unit_;
  s.done = done_.load(std::memory_order_relaxed);
  s.total = total_.load(std::memory_order_relaxed);
  s.gap = gap_;
  s.elapsed_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return s;
}

ProgressSnapshot Progress::Snapshot() const {
  std::lock_guard lock(mutex_);
  return SnapshotLocked();
}

void Progress::MaybePrint(bool force_now) {
  const std::int64_t now = NowNanoseconds();
  if (!force_now && now < next_print_ns_.load(std::memory_order_relaxed)) return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  if (!force_now && now < next_print_ns_.load(std::memory_order_relaxed)) return;
  if (phase_.empty()) return;  // e.g. SetContext before the first phase: nothing to show yet
  next_print_ns_.store(now + static_cast<std::int64_t>(min_interval_seconds_ * 1e9),
                       std::memory_order_relaxed);
  std::string line = FormatProgressLine(SnapshotLocked());
  if (max_width_ > 0 && line.size() > max_width_) line.resize(max_width_);
  const std::size_t width = line.size();
  if (width < last_width_) line.append(last_width_ - width, ' ');
  last_width_ = width;
  printed_ = true;
  printed_once_.store(true, std::memory_order_relaxed);
  Emit("\r" + line);
}

void Progress::Finish() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (!printed_) return;
  Emit("\r" + std::string(last_width_, ' ') + "\r");
  printed_ = false;
  last_width_ = 0;
}

void Progress::CheckCancel() {
  const std::int64_t now = NowNanoseconds();
  if (now < next_cancel_ns_.load(std::memory_order_relaxed)) return;
  next_cancel_ns_.store(now + cancel_interval_ns_, std::memory_order_relaxed);
  if (cancel_()) throw Cancelled();
}

void Progress::Emit(std::string_view text) { sink_(text); }

}  // namespace fbv::bounds

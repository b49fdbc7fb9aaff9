// prtlab/core/progress.h — how far a long stage is, on stderr: one small reporter for every
// stage that loops over vertices (precompute's transfer passes, bounces, the glossy matrices).
//
// Styles (ProgressStyle), chosen once per process by default_progress_style():
//   Bar    stderr is a terminal: one line redrawn in place (at most every 0.1 s), ended with a
//          newline when the stage is done:
//            prtlab: transfer_shadowed [##########..........]  52%  9984/19108 vertices  3.2 s, ~3
//            s left
//   Lines  a pipe or a file (CI logs, `make demo | tee`, the grader): a plain line per tenth,
//          so a log stays readable (no carriage returns):
//            prtlab: transfer_shadowed: 50% (9554/19108 vertices, 3.1 s)
//   Off    nothing.
// $PRTLAB_PROGRESS = bar | lines | off overrides the choice (e.g. lines on a terminal).
//
// A stage that is done within ProgressOptions::quiet_s prints nothing in either style (the
// precompute stage table reports it); one that runs longer always ends with its 100% line.
// add() may be called from any thread (parallel_for chunks); printing never blocks a worker
// for longer than one fprintf, and a bar is redrawn by whichever worker gets the lock.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>

namespace prt {

enum class ProgressStyle { Off, Lines, Bar };

/// $PRTLAB_PROGRESS (bar, lines, off) if set to one of those; else Bar when stderr is a
/// terminal and $TERM is not "dumb", Lines otherwise.
ProgressStyle default_progress_style();

/// How a stage reports (TransferSolver and the glossy stage take one).
struct ProgressOptions {
  bool enabled = false;                ///< false: nothing at all
  std::optional<ProgressStyle> style;  ///< unset: default_progress_style()
  std::FILE* out = nullptr;            ///< nullptr: stderr (tests pass a file)
  double quiet_s = 1.0;                ///< a stage done sooner than this prints nothing
};

class Progress {
 public:
  /// stage names the line ("transfer_shadowed"); total items of `unit` ("vertices") to do.
  Progress(const ProgressOptions& options, std::string stage, size_t total,
           std::string unit = "vertices");
  ~Progress();  ///< finish()
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// n more items done (thread-safe).
  void add(size_t n);
  /// The stage is over: a bar gets its last draw and a newline, lines their 100% line (only
  /// if the stage ran past quiet_s or printed already). Idempotent. Called on unwinding too:
  /// then a drawn bar is ended with a newline, so an error message starts on its own line.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  double elapsed() const;
  std::string line(size_t done, bool bar) const;
  void draw_bar(size_t done, bool final);

  ProgressStyle style_;
  std::FILE* out_;
  double quiet_s_;
  std::string stage_, unit_;
  size_t total_;
  Clock::time_point t0_;
  std::atomic<size_t> done_{0};
  std::atomic<int> tenths_printed_{0};      ///< Lines: the last tenth printed
  std::atomic<bool> printed_{false};        ///< anything printed yet
  std::atomic<long long> next_draw_us_{0};  ///< Bar: no redraw before this (µs since t0_)
  std::mutex mutex_;                        ///< one writer at a time
  bool finished_ = false;
};

}  // namespace prt

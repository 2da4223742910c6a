#include "bounds/engine/search.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>

#include "bounds/engine/evaluate.h"
#include "bounds/progress.h"

namespace fbv::bounds::engine {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct NodeLess {
  bool operator()(const Node& a, const Node& b) const { return a.upper < b.upper; }
};

bool Gap(double lo, double hi, const BnbOptions& o) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return false;
  const double gap = hi - lo;
  return gap <= o.abs_tol || gap <= o.rel_tol * std::max(std::abs(lo), std::abs(hi));
}

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// CPU seconds of the calling thread (not wall time: on a loaded machine the wall clock would
/// count the time the thread waits for a core, and make every box look expensive).
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

BnbResult SearchSup(const Objective& f, const Region& region, const BnbOptions& o) {
  const auto start = Clock::now();
  const auto elapsed = [&] { return SecondsSince(start); };
  const EvalPolicy policy = EvalPolicy::From(o);
  BnbResult res;
  double lo = -kInf;
  double finished_hi = -kInf;  // upper bounds of boxes that cannot be bisected further
  std::priority_queue<Node, std::vector<Node>, NodeLess> queue;

  const auto absorb = [&](Evaluated& e) {
    ++res.boxes_processed;
    if (!e.meets) return;
    res.nan_seen = res.nan_seen || e.nan;
    if (e.point && e.point_value.lower() > lo) {
      lo = e.point_value.lower();
      res.witness = e.point;
      res.witness_value = e.point_value;
    }
    if (e.node.upper < lo) return;  // cannot hold the sup: a point of the region beats it
    const int w = WidestCoordinate(e.node.box);
    if (Width(e.node.box[w]) <= o.min_width) {
      finished_hi = std::max(finished_hi, e.node.upper);
      return;
    }
    queue.push(std::move(e.node));
  };

  const double t_root = ThreadCpuSeconds();
  Evaluated root = EvaluateBox(f, region, region.box, policy, lo);
  // Mean CPU seconds per box evaluation, measured in the last serial round on the calling thread.
  // Decides only serial or parallel, never a result.
  double box_seconds = ThreadCpuSeconds() - t_root;
  if (!root.meets) {
    res.stop = BnbStop::kEmptyRegion;
    res.enclosure = Interval::empty();
    return res;
  }
  absorb(root);
  const auto current_hi = [&] {
    double hi = finished_hi;
    if (!queue.empty()) hi = std::max(hi, queue.top().upper);
    return hi;
  };

  if (o.progress) {
    o.progress->SetPhase(o.progress_label, static_cast<std::uint64_t>(std::max(0L, o.max_boxes)), "boxes");
    o.progress->SetTimeBudget(o.max_seconds);
  }
  const int threads = o.parallel ? std::max(1, tbb::this_task_arena::max_concurrency()) : 1;
  res.stop = BnbStop::kConverged;
  std::vector<IVec> children;
  std::vector<Evaluated> evaluated;
  while (true) {
    res.max_queue = std::max<long>(res.max_queue, static_cast<long>(queue.size()));
    const double hi = current_hi();
    if (o.progress) {
      o.progress->SetDone(static_cast<std::uint64_t>(res.boxes_processed));
      if (std::isfinite(hi - lo)) o.progress->SetGap(hi - lo);
    }
    if (o.threshold && (hi < *o.threshold || lo >= *o.threshold)) {
      res.stop = BnbStop::kDecided;
      break;
    }
    if (o.stop_at_point && lo >= *o.stop_at_point) {
      res.stop = BnbStop::kDecided;
      break;
    }
    if (queue.empty()) {
      res.stop = finished_hi > -kInf && !Gap(lo, hi, o) ? BnbStop::kNotBisectable
                                                         : BnbStop::kConverged;
      break;
    }
    if (Gap(lo, hi, o)) {
      res.stop = BnbStop::kConverged;
      break;
    }
    if (res.boxes_processed >= o.max_boxes) {
      res.stop = BnbStop::kBoxBudget;
      break;
    }
    if (elapsed() >= o.max_seconds) {
      res.stop = BnbStop::kTimeBudget;
      break;
    }
    const int batch = std::max(1, std::min<int>(o.batch, static_cast<int>(queue.size())));
    children.clear();
    children.reserve(2 * batch);
    for (int b = 0; b < batch && !queue.empty(); ++b) {
      // Moved out before pop: pop compares only `upper`, which a move leaves intact.
      Node n = std::move(const_cast<Node&>(queue.top()));
      queue.pop();
      if (n.upper < lo) continue;
      const int w = n.split >= 0 ? n.split : WidestCoordinate(n.box);
      const double m = Mid(n.box[w]);
      IVec left = n.box, right = std::move(n.box);
      left[w] = Interval(left[w].lower(), m);
      right[w] = Interval(m, right[w].upper());
      children.push_back(std::move(left));
      children.push_back(std::move(right));
    }
    evaluated.assign(children.size(), Evaluated{});
    const double round_lo = lo;
    const auto work = [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i)
        evaluated[i] = EvaluateBox(f, region, children[i], policy, round_lo);
    };
    const double n_children = static_cast<double>(children.size());
    // Every 64th round of a parallel run is serial, to measure the box cost again (parallel wall
    // time would hide the overhead that decides whether threads pay).
    const bool remeasure = res.parallel_rounds > 0 && (res.parallel_rounds + res.serial_rounds) % 64 == 0;
    const bool go_parallel = threads > 1 && children.size() > 1 && !remeasure &&
                             box_seconds * n_children >= o.parallel_min_round_seconds;
    const double t_round = ThreadCpuSeconds();
    if (go_parallel) {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, children.size()), work);
      ++res.parallel_rounds;
    } else {
      work(tbb::blocked_range<size_t>(0, children.size()));
      box_seconds = (ThreadCpuSeconds() - t_round) / n_children;
      ++res.serial_rounds;
    }
    for (Evaluated& e : evaluated) absorb(e);
  }
  const double hi = current_hi();
  res.enclosure = Interval(std::min(lo, hi), hi, true);
  if (res.nan_seen && !(lo > -kInf)) res.enclosure = Interval(-kInf, kInf, true);
  res.seconds = elapsed();
  return res;
}

}  // namespace fbv::bounds::engine

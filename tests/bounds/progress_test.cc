// Tests of the stderr progress reporter (bounds/progress.h).
#include "bounds/progress.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bounds/branch_and_bound.h"
#include "bounds/errors.h"

namespace fbv::bounds {
namespace {

TEST(ProgressTest, FormatsPhaseCountsGapAndEta) {
  ProgressSnapshot s;
  s.phase = "branch-and-bound";
  s.unit = "boxes";
  s.done = 250;
  s.total = 1000;
  s.gap = 3.0e-4;
  s.elapsed_seconds = 10.0;
  // ETA = 10 s * 750 / 250 = 30 s.
  EXPECT_EQ(FormatProgressLine(s),
            "[branch-and-bound] 250/1000 boxes (25.0%)  gap 3.00e-04  elapsed 10s  ETA 30s");
}

TEST(ProgressTest, UnknownTotalHasNoPercentageAndNoEta) {
  ProgressSnapshot s;
  s.phase = "find-S";
  s.unit = "steps";
  s.done = 7;
  s.elapsed_seconds = 0.5;
  EXPECT_EQ(FormatProgressLine(s), "[find-S] 7 steps  elapsed 500ms");
}

TEST(ProgressTest, FormatsDurations) {
  EXPECT_EQ(FormatDuration(0.25), "250ms");
  EXPECT_EQ(FormatDuration(12.4), "12s");
  EXPECT_EQ(FormatDuration(185.0), "3m05s");
  EXPECT_EQ(FormatDuration(7620.0), "2h07m");
  EXPECT_EQ(FormatDuration(-1.0), "?");
}

TEST(ProgressTest, QuietPrintsNothing) {
  std::string out;
  Progress p({.quiet = true, .force = true, .sink = [&](std::string_view t) { out += t; }});
  EXPECT_FALSE(p.enabled());
  p.SetPhase("reproduce", 10, "cells");
  p.Advance(5);
  p.Finish();
  EXPECT_EQ(out, "");
}

TEST(ProgressTest, NotATerminalPrintsNothingUnlessForced) {
  // ctest runs tests with stderr redirected, so stderr is not a terminal here.
  if (isatty(STDERR_FILENO) == 1) GTEST_SKIP() << "stderr is a terminal in this run";
  std::string out;
  Progress p({.sink = [&](std::string_view t) { out += t; }});
  EXPECT_FALSE(p.enabled());
  p.SetPhase("reproduce", 10, "cells");
  p.Advance(10);
  p.Finish();
  EXPECT_EQ(out, "");
}

TEST(ProgressTest, PrintsPhaseLineAndClearsOnFinish) {
  std::vector<std::string> lines;
  Progress p({.min_interval_seconds = 3600.0, .force = true,
              .sink = [&](std::string_view t) { lines.emplace_back(t); }});
  ASSERT_TRUE(p.enabled());
  p.SetPhase("reproduce", 12, "cells");  // a new phase always prints
  p.Advance(3);                          // rate-limited: within the hour, no new line
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("\r[reproduce] 0/12 cells (0.0%)", 0), 0u) << lines[0];
  EXPECT_EQ(p.Snapshot().done, 3u);
  p.Finish();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "\r" + std::string(lines[0].size() - 1, ' ') + "\r");
  p.Finish();  // idempotent
  EXPECT_EQ(lines.size(), 2u);
}

TEST(ProgressTest, CountsEveryAdvanceFromManyThreads) {
  std::string out;
  Progress p({.min_interval_seconds = 0.0, .force = true,
              .sink = [&](std::string_view t) { out += t; }});  // sink runs under the lock
  p.SetPhase("branch-and-bound", 0, "boxes");
  std::vector<std::thread> workers;
  for (int t = 0; t < 4; ++t) {
    workers.emplace_back([&] {
      for (int i = 0; i < 5000; ++i) {
        p.Advance();
        p.AddTotal(1);
        if (i % 100 == 0) p.SetGap(1.0 / (i + 1));
      }
    });
  }
  for (auto& w : workers) w.join();
  const ProgressSnapshot s = p.Snapshot();
  EXPECT_EQ(s.done, 20000u);
  EXPECT_EQ(s.total, 20000u);
  EXPECT_NE(out.find("[branch-and-bound]"), std::string::npos);
}

TEST(ProgressTest, ContextPrefixAndDetailSuffix) {
  ProgressSnapshot s;
  s.context = "find-S step 3/10, S = 0.75, last CERTIFIED";
  s.phase = "wbar";
  s.unit = "boxes";
  s.done = 100;
  s.total = 400;
  s.elapsed_seconds = 2.0;
  s.detail = "cells 12/48";
  EXPECT_EQ(FormatProgressLine(s),
            "[find-S step 3/10, S = 0.75, last CERTIFIED | wbar] 100/400 boxes (25.0%)  "
            "elapsed 2s  ETA 6s  cells 12/48");
}

TEST(ProgressTest, TimeBudgetCapsTheEta) {
  ProgressSnapshot s;
  s.phase = "Lhat";
  s.unit = "boxes";
  s.done = 1000;
  s.total = 4000000;  // the box budget is far away ...
  s.elapsed_seconds = 2.0;
  s.time_budget_seconds = 5.0;  // ... the time budget ends in 3 s
  EXPECT_EQ(FormatProgressLine(s), "[Lhat] 1000/4000000 boxes (0.0%)  elapsed 2s  ETA 3s");
  s.total = 0;  // unknown total: the budget alone gives the ETA
  EXPECT_EQ(FormatProgressLine(s), "[Lhat] 1000 boxes  elapsed 2s  ETA 3s");
  s.total = 1500;  // the count estimate (1 s) is sooner than the budget
  EXPECT_EQ(FormatProgressLine(s).substr(FormatProgressLine(s).find("ETA")), "ETA 1s");
  s.elapsed_seconds = 9.0;  // past the budget
  s.total = 0;
  EXPECT_NE(FormatProgressLine(s).find("ETA 0ms"), std::string::npos);
}

TEST(ProgressTest, PhaseChangesAreRateLimitedAfterTheFirstLine) {
  std::vector<std::string> lines;
  Progress p({.min_interval_seconds = 3600.0, .force = true,
              .sink = [&](std::string_view t) { lines.emplace_back(t); }});
  p.SetContext("find-S step 1/10");  // no phase yet: nothing to print
  EXPECT_TRUE(lines.empty());
  for (int i = 0; i < 500; ++i) p.SetPhase("Sstar", 100, "boxes");  // hundreds of short searches
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("\r[find-S step 1/10 | Sstar] 0/100 boxes", 0), 0u) << lines[0];
}

TEST(ProgressTest, CutsLinesToTheWidth) {
  std::vector<std::string> lines;
  Progress p({.force = true, .sink = [&](std::string_view t) { lines.emplace_back(t); },
              .max_width = 20});
  p.SetPhase("branch-and-bound", 1000, "boxes");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "\r[branch-and-bound] 0");
}

TEST(ProgressTest, BranchAndBoundReportsBoxesOfTheBudgetAndTheGap) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  std::vector<std::string> lines;
  std::mutex mutex;
  Progress p({.min_interval_seconds = 0.0, .force = true, .sink = [&](std::string_view t) {
                std::lock_guard lock(mutex);
                lines.emplace_back(t);
              }});
  // sup of -(x^2 + y^2) + x over the unit box: many rounds before the gap closes.
  Objective f;
  f.enclose = [](const IVec& b) { return -(Square(b[0]) + Square(b[1])) + b[0]; };
  BnbOptions o;
  o.rel_tol = 1e-9;
  o.abs_tol = 1e-12;
  o.max_boxes = 5000;
  o.max_seconds = 30.0;
  o.progress = &p;
  o.progress_label = "Lhat";
  IVec box(2);
  box[0] = Interval(-1.0, 1.0);
  box[1] = Interval(-1.0, 1.0);
  const BnbResult r = Maximize(f, Region::Box(box), o);
  const ProgressSnapshot s = p.Snapshot();
  EXPECT_EQ(s.phase, "Lhat");
  EXPECT_EQ(s.unit, "boxes");
  EXPECT_EQ(s.total, 5000u);
  EXPECT_GT(s.done, 0u);
  EXPECT_LE(s.done, static_cast<std::uint64_t>(r.boxes_processed));
  ASSERT_TRUE(s.gap.has_value());
  EXPECT_GE(*s.gap, 0.0);
  EXPECT_EQ(s.time_budget_seconds, 30.0);
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines.front().rfind("\r[Lhat] 0/5000 boxes (0.0%)", 0), 0u) << lines.front();
  EXPECT_NE(lines.back().find("gap "), std::string::npos) << lines.back();
  EXPECT_NE(lines.back().find("ETA "), std::string::npos) << lines.back();
}

TEST(ProgressTest, BranchAndBoundWithoutProgressIsUnchanged) {
  Objective f;
  f.enclose = [](const IVec& b) { return -(Square(b[0]) + Square(b[1])) + b[0]; };
  BnbOptions o;
  o.max_boxes = 3000;
  IVec box(2);
  box[0] = Interval(-1.0, 1.0);
  box[1] = Interval(-1.0, 1.0);
  const BnbResult a = Maximize(f, Region::Box(box), o);
  Progress quiet({.quiet = true});
  o.progress = &quiet;
  const BnbResult b = Maximize(f, Region::Box(box), o);
  EXPECT_EQ(a.boxes_processed, b.boxes_processed);
  EXPECT_EQ(a.enclosure.lower(), b.enclosure.lower());
  EXPECT_EQ(a.enclosure.upper(), b.enclosure.upper());
}

TEST(ProgressTest, CancelStopsABranchAndBoundWithCancelled) {
  // A quiet Progress with a cancel callback: the search asks it each round and stops by
  // throwing bounds::Cancelled once it says so (the Python module's Ctrl-C path).
  int asked = 0;
  Progress p({.quiet = true, .cancel = [&] { return ++asked >= 3; }, .cancel_interval_seconds = 0.0});
  EXPECT_FALSE(p.enabled());
  Objective f;
  f.enclose = [](const IVec& b) { return -(Square(b[0]) + Square(b[1])) + b[0]; };
  BnbOptions o;
  o.rel_tol = 1e-12;
  o.abs_tol = 1e-15;
  o.max_boxes = 200000;
  o.max_seconds = 60.0;
  o.progress = &p;
  IVec box(2);
  box[0] = Interval(-1.0, 1.0);
  box[1] = Interval(-1.0, 1.0);
  EXPECT_THROW(Maximize(f, Region::Box(box), o), Cancelled);
  EXPECT_EQ(asked, 3);
}

TEST(ProgressTest, CancelIsRateLimitedAndAdvanceNeverAsks) {
  int asked = 0;
  Progress p({.quiet = true, .cancel = [&] { return ++asked > 1000; }, .cancel_interval_seconds = 3600.0});
  p.SetPhase("x", 10);
  for (int i = 0; i < 100; ++i) p.SetDone(i), p.Advance();
  EXPECT_EQ(asked, 1);
}

}  // namespace
}  // namespace fbv::bounds

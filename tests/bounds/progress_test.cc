// Tests of the stderr progress reporter (bounds/progress.h).
#include "bounds/progress.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>
#include <thread>
#include <vector>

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

}  // namespace
}  // namespace fbv::bounds

// Progress (core/progress.h): what each style prints, read back from a temporary file.
#include "core/progress.h"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/parallel.h"

namespace {

/// Runs f with a Progress writing to a temporary file; returns what it wrote.
template <typename F>
std::string captured(prt::ProgressStyle style, double quiet_s, F f) {
  std::FILE* file = std::tmpfile();
  {
    prt::ProgressOptions o{true, style, file, quiet_s};
    f(o);
  }
  std::rewind(file);
  std::string text;
  for (int c; (c = std::fgetc(file)) != EOF;) text.push_back(static_cast<char>(c));
  std::fclose(file);
  return text;
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

TEST(Progress, LinesStylePrintsOneLinePerTenthWithoutCarriageReturns) {
  const std::string out = captured(prt::ProgressStyle::Lines, 0.0, [](auto& o) {
    prt::Progress p(o, "transfer_shadowed", 1000);
    for (int i = 0; i < 100; ++i) p.add(10);
  });
  EXPECT_EQ(count(out, "\n"), 10u) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos);
  EXPECT_NE(out.find("prtlab: transfer_shadowed: 10% (100/1000 vertices, "), std::string::npos)
      << out;
  EXPECT_NE(out.find("prtlab: transfer_shadowed: 100% (1000/1000 vertices, "), std::string::npos)
      << out;
}

TEST(Progress, LinesStyleFromManyThreadsPrintsEachTenthOnceInOrder) {
  const std::string out = captured(prt::ProgressStyle::Lines, 0.0, [](auto& o) {
    prt::Progress p(o, "bounce_1", 10000);
    prt::parallel_for(10000, 7, [&](size_t b, size_t e, int) { p.add(e - b); });
  });
  EXPECT_EQ(count(out, "\n"), 10u) << out;
  int last = 0;
  const std::string head = "prtlab: bounce_1: ";
  for (size_t at = out.find(head); at != std::string::npos; at = out.find(head, at + 1)) {
    const int pct = std::stoi(out.substr(at + head.size()));
    EXPECT_GT(pct, last) << out;
    last = pct;
  }
  EXPECT_EQ(last, 100) << out;
}

TEST(Progress, BarStyleRedrawsInPlaceAndEndsWithANewline) {
  const std::string out = captured(prt::ProgressStyle::Bar, 0.0, [](auto& o) {
    prt::Progress p(o, "transfer_unshadowed", 50, "vertices");
    for (int i = 0; i < 50; ++i) p.add(1);
  });
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front(), '\r');
  EXPECT_EQ(count(out, "\n"), 1u) << out;
  EXPECT_EQ(out.back(), '\n');
  EXPECT_NE(out.find("[####################] 100%  50/50 vertices"), std::string::npos) << out;
}

TEST(Progress, AQuickStagePrintsNothing) {
  for (auto style : {prt::ProgressStyle::Lines, prt::ProgressStyle::Bar}) {
    const std::string out = captured(style, 60.0, [](auto& o) {
      prt::Progress p(o, "transfer_unshadowed", 100);
      p.add(100);
    });
    EXPECT_EQ(out, "");
  }
}

TEST(Progress, OffAndDisabledPrintNothing) {
  EXPECT_EQ(captured(prt::ProgressStyle::Off, 0.0,
                     [](auto& o) {
                       prt::Progress p(o, "x", 10);
                       p.add(10);
                     }),
            "");
  EXPECT_EQ(captured(prt::ProgressStyle::Lines, 0.0,
                     [](auto& o) {
                       o.enabled = false;
                       prt::Progress p(o, "x", 10);
                       p.add(10);
                     }),
            "");
}

TEST(Progress, AFailingStageEndsItsBarLineAndClaimsNoHundredPercent) {
  const std::string out = captured(prt::ProgressStyle::Bar, 0.0, [](auto& o) {
    try {
      prt::Progress p(o, "transfer_shadowed", 100);
      p.add(40);
      throw std::runtime_error("vertex 41 is NaN");
    } catch (const std::runtime_error&) {
    }
  });
  EXPECT_EQ(out.back(), '\n');
  EXPECT_EQ(out.find("100%"), std::string::npos) << out;
  EXPECT_NE(out.find(" 40%"), std::string::npos) << out;
}

TEST(Progress, EnvironmentChoosesTheStyle) {
  ::setenv("PRTLAB_PROGRESS", "off", 1);
  EXPECT_EQ(prt::default_progress_style(), prt::ProgressStyle::Off);
  ::setenv("PRTLAB_PROGRESS", "bar", 1);
  EXPECT_EQ(prt::default_progress_style(), prt::ProgressStyle::Bar);
  ::setenv("PRTLAB_PROGRESS", "lines", 1);
  EXPECT_EQ(prt::default_progress_style(), prt::ProgressStyle::Lines);
  ::unsetenv("PRTLAB_PROGRESS");
}

}  // namespace

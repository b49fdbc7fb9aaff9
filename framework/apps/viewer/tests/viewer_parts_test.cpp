// Tests of the viewer's parts that need no window: the frame time it shows (frame_timer.h), the
// orbit camera (orbit_camera.h) and the test script's frame-by-frame decisions
// (viewer_script.h).
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "apps/viewer/frame_timer.h"
#include "apps/viewer/orbit_camera.h"
#include "apps/viewer/viewer_script.h"

namespace prt::viewer {
namespace {

// Regression (issue 13): a 10-frame run whose first frame starts 1 µs after the clock does and
// whose frames then take 16 ms each. The old moving average, seeded with 1/(1 µs) and decayed by
// 0.9 per frame, still read thousands of fps at frame 10 ("3833.3 fps" in a screenshot of the
// default scene); the median of the intervals is the frame time.
TEST(FrameTimer, IsTheMedianIntervalNotSkewedByTheFirstFrame) {
  FrameTimer t;
  double now = 100.0;
  t.tick(now);
  now += 1e-6;
  t.tick(now);
  for (int i = 0; i < 9; ++i) t.tick(now += 0.016);
  EXPECT_EQ(t.samples(), 10u);
  EXPECT_NEAR(t.median_s(), 0.016, 1e-12);
}

TEST(FrameTimer, NothingBeforeTwoTicksAndAWindowOfTheLastN) {
  FrameTimer t(4);
  EXPECT_EQ(t.median_s(), 0.0);
  t.tick(0.0);
  EXPECT_EQ(t.samples(), 0u);
  EXPECT_EQ(t.median_s(), 0.0);
  // Intervals 1, 2, 3, 4 s, then 10, 10, 10: the window keeps the last four (4, 10, 10, 10).
  double now = 0;
  for (double dt : {1.0, 2.0, 3.0, 4.0}) t.tick(now += dt);
  EXPECT_DOUBLE_EQ(t.median_s(), 2.5);  // even count: the mean of the middle two
  for (int i = 0; i < 3; ++i) t.tick(now += 10.0);
  EXPECT_EQ(t.samples(), 4u);
  EXPECT_DOUBLE_EQ(t.median_s(), 10.0);
}

TEST(FrameTimer, OneSlowFrameDoesNotMoveTheMedian) {
  FrameTimer t;
  double now = 0;
  t.tick(now);
  for (int i = 0; i < 20; ++i) t.tick(now += (i == 7 ? 2.0 : 0.020));  // a 2 s shader compile
  EXPECT_NEAR(t.median_s(), 0.020, 1e-12);
}

TEST(OrbitCamera, ThroughTheSceneCameraGivesItBack) {
  Camera c;
  c.eye = {0.0, 2.4, 5.5};
  c.target = {0.0, 0.8, 0.0};
  const OrbitCamera o = OrbitCamera::through(c);
  const Camera back = o.camera(c);
  EXPECT_LT(glm::length(back.eye - c.eye), 1e-5);
  EXPECT_EQ(back.target, c.target);
  EXPECT_EQ(back.up, glm::dvec3(0, 1, 0));
}

TEST(OrbitCamera, DragKeepsTheDistanceAndClampsThePitchZoomScales) {
  Camera c;
  c.eye = {3.0, 0.0, 0.0};
  c.target = {0.0, 0.0, 0.0};
  OrbitCamera o = OrbitCamera::through(c);
  o.orbit(100.0f, 1e6f);  // far past the pole
  EXPECT_FLOAT_EQ(o.pitch, OrbitCamera::kMaxPitch);
  EXPECT_NEAR(glm::length(o.camera(c).eye - c.target), 3.0, 1e-5);
  o.zoom(2.0);
  EXPECT_NEAR(o.distance, 3.0 * 0.81, 1e-5);
}

TEST(ScriptRun, FramesThenOneScreenshotThenStop) {
  ScriptRun run({3, "a.png", ""});
  const auto t = ScriptRun::Clock::now();
  EXPECT_EQ(run.shot_for(0, true), "");
  EXPECT_FALSE(run.finished_after(0, true, t));
  EXPECT_FALSE(run.finished_after(1, true, t));
  EXPECT_EQ(run.shot_for(2, true), "a.png");
  EXPECT_TRUE(run.finished_after(2, true, t));
}

TEST(ScriptRun, AfterReloadWaitsForAFrameDrawnWithTheReloadAndTimesOut) {
  ScriptRun run({1, "a.png", "b.png"});
  const auto t = ScriptRun::Clock::now();
  run.note_reload();  // before the first screenshot: does not count
  EXPECT_EQ(run.shot_for(0, true), "a.png");
  EXPECT_FALSE(run.finished_after(0, true, t));
  EXPECT_EQ(run.shot_for(1, true), "");  // waiting, nothing reloaded yet
  EXPECT_FALSE(run.finished_after(1, true, t));
  run.note_reload();
  EXPECT_EQ(run.shot_for(2, false), "");  // the reload failed to compile: waited out
  EXPECT_FALSE(run.finished_after(2, false, t));
  EXPECT_EQ(run.shot_for(3, true), "b.png");
  EXPECT_TRUE(run.finished_after(3, true, t));
  EXPECT_FALSE(run.timed_out(t + ViewerScript::kReloadTimeout));
  EXPECT_TRUE(run.timed_out(t + ViewerScript::kReloadTimeout + std::chrono::seconds(1)));
}

}  // namespace
}  // namespace prt::viewer

// The progress line's time-left estimate (apps/step_eta.h) on synthetic step durations: steady
// steps give the exact time left; a slow first step (the warm-up) is left out; nothing is
// estimated before a few steps; a window of whole output periods averages slow writing steps in
// their true share; the window follows a change of pace.
#include "apps/step_eta.h"

#include <gtest/gtest.h>

#include <cmath>

namespace bubbles::apps {
namespace {

TEST(StepEta, ConstantStepsGiveTheExactTimeLeft) {
  StepEta eta(100);
  eta.record(0, 5.0);  // the time before step 0 (setup) is no step
  for (int s = 1; s <= 10; ++s) eta.record(s, 0.25);
  ASSERT_TRUE(eta.ready());
  EXPECT_EQ(eta.seconds_per_step(), 0.25);
  EXPECT_EQ(eta.remaining_seconds(), 90 * 0.25);
  for (int s = 11; s <= 100; ++s) eta.record(s, 0.25);
  EXPECT_EQ(eta.remaining_seconds(), 0);
}

TEST(StepEta, NoEstimateUntilAFewStepsAfterTheFirst) {
  StepEta eta(50);
  EXPECT_FALSE(eta.ready());
  EXPECT_TRUE(std::isnan(eta.remaining_seconds()));
  eta.record(1, 1.0);  // warm-up: not counted
  eta.record(2, 1.0);
  eta.record(3, 1.0);
  EXPECT_FALSE(eta.ready());
  EXPECT_TRUE(std::isnan(eta.seconds_per_step()));
  eta.record(4, 1.0);
  EXPECT_TRUE(eta.ready());
  EXPECT_EQ(eta.remaining_seconds(), 46.0);
}

TEST(StepEta, ASlowFirstStepDoesNotDominate) {
  // A 15 s run: a 10 s first step, then 100 steps of 0.05 s. The first-step rate would say
  // 1000 s left; the estimate says 100 steps * 0.05 s, once three steps after it are timed.
  StepEta eta(101);
  eta.record(1, 10.0);
  for (int s = 2; s <= 4; ++s) eta.record(s, 0.05);
  ASSERT_TRUE(eta.ready());
  EXPECT_DOUBLE_EQ(eta.remaining_seconds(), 97 * 0.05);
}

TEST(StepEta, SeveralStepsAtOnceShareTheirTime) {
  StepEta eta(20);
  eta.record(1, 3.0);
  eta.record(5, 2.0);  // steps 2..5: 0.5 s each
  EXPECT_EQ(eta.seconds_per_step(), 0.5);
  EXPECT_EQ(eta.remaining_seconds(), 7.5);
  eta.record(5, 100.0);  // not a new step: ignored
  eta.record(6, -1.0);   // a clock going back: ignored
  EXPECT_EQ(eta.remaining_seconds(), 7.5);
}

TEST(StepEta, AWindowOfWholeOutputPeriodsAveragesTheWritingSteps) {
  EXPECT_EQ(window_for_output_every(1), 20);
  EXPECT_EQ(window_for_output_every(3), 21);
  EXPECT_EQ(window_for_output_every(10), 20);
  EXPECT_EQ(window_for_output_every(50), 50);
  EXPECT_EQ(window_for_output_every(1000000), 100000);
  // Every 10th step writes files: 1.9 s against 0.1 s. The mean of a whole period is 0.28 s, at
  // every step once the window is full, whichever step was last.
  EtaOptions o;
  o.window = window_for_output_every(10);
  StepEta eta(1000, o);
  eta.record(1, 50.0);
  for (int s = 2; s <= 400; ++s) {
    eta.record(s, s % 10 == 0 ? 1.9 : 0.1);
    if (s >= 21) {
      ASSERT_NEAR(eta.seconds_per_step(), 0.28, 1e-12) << s;
    }
  }
  EXPECT_NEAR(eta.remaining_seconds(), 600 * 0.28, 1e-9);
}

TEST(StepEta, TheWindowFollowsAChangeOfPace) {
  EtaOptions o;
  o.window = 4;
  StepEta eta(100, o);
  eta.record(1, 9.0);
  for (int s = 2; s <= 10; ++s) eta.record(s, 1.0);
  EXPECT_EQ(eta.seconds_per_step(), 1.0);
  for (int s = 11; s <= 14; ++s) eta.record(s, 2.0);  // bubbles multiplied: slower steps
  EXPECT_EQ(eta.seconds_per_step(), 2.0);
  EXPECT_EQ(eta.remaining_seconds(), 172.0);
}

}  // namespace
}  // namespace bubbles::apps

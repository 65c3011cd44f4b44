// The synthetic source: the scene's rendered views, moving from frame to frame, with
// timestamps exactly one period apart.
#include "core/capture/synthetic_source.h"

#include <gtest/gtest.h>

#include "core/capture/detached_jobs.h"

namespace fslab {
namespace {

using namespace std::chrono_literals;

TEST(SyntheticSource, FloorSceneMovesAndKeepsItsPeriod) {
  SyntheticOptions o;
  o.fps = 25;
  o.motion_steps = 3;
  o.realtime = false;
  o.frames = 4;
  o.image_scale = 0.125;  // 192 x 192: quick to render
  auto src = makeSyntheticSource("floor", o);
  src->start();
  std::vector<StereoFrame> frames;
  for (;;) {
    PopResult p = src->pop(60s);
    if (p.status == PopStatus::End) break;
    ASSERT_EQ(p.status, PopStatus::Frame);
    frames.push_back(p.frame);
  }
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].left.size(), cv::Size(192, 192));
  EXPECT_EQ(frames[0].left.type(), CV_8UC1);
  for (std::size_t i = 1; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].index, static_cast<long>(i));
    EXPECT_EQ(frames[i].t_left_ns - frames[i - 1].t_left_ns, 40'000'000);
    EXPECT_EQ(frames[i].t_left_ns, frames[i].t_right_ns);
  }
  // The box moves: consecutive steps differ; after a full turn the image repeats.
  EXPECT_GT(cv::norm(frames[0].left, frames[1].left, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(frames[1].right, frames[2].right, cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(frames[0].left, frames[3].left, cv::NORM_INF), 0.0);
  // The two cameras see the scene from different places.
  EXPECT_GT(cv::norm(frames[0].left, frames[0].right, cv::NORM_L1), 0.0);
  src->stop();
  EXPECT_TRUE(waitForBackgroundJobs(60s));
}

}  // namespace
}  // namespace fslab

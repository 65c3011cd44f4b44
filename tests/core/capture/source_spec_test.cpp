#include "core/capture/source_spec.h"

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace fslab::capture {
namespace {

TEST(SourceSpec, ParsesEverySpecForm) {
  auto a = parseSourceSpec("aravis:Aravis-Fake-GV01,Aravis-Fake-GV02");
  EXPECT_EQ(a.kind, SourceSpec::Kind::Aravis);
  EXPECT_EQ(a.ids, (std::vector<std::string>{"Aravis-Fake-GV01", "Aravis-Fake-GV02"}));
  auto m = parseSourceSpec("aravis-mixed:Basler-123");
  EXPECT_EQ(m.kind, SourceSpec::Kind::AravisMixed);
  EXPECT_TRUE(m.mixed());
  auto v = parseSourceSpec("v4l2:/dev/video0,/dev/video2");
  EXPECT_EQ(v.kind, SourceSpec::Kind::V4l2);
  EXPECT_EQ(v.ids[1], "/dev/video2");
  EXPECT_EQ(parseSourceSpec("v4l2-mixed:/dev/video4").ids[0], "/dev/video4");
  auto rec = parseSourceSpec("recording:/data/rec one");
  EXPECT_EQ(rec.kind, SourceSpec::Kind::Recording);
  EXPECT_EQ(rec.target, "/data/rec one");
  EXPECT_EQ(parseSourceSpec("synthetic:floor").target, "floor");
}

TEST(SourceSpec, RejectsMalformedForms) {
  for (const char* bad : {"aravis:ONE", "aravis:A,", "aravis:A,A", "v4l2:/dev/video0", "v4l2-mixed:a,b",
                          "recording:", "synthetic:", "usb:/dev/video0", "floor"})
    EXPECT_THROW(parseSourceSpec(bad), InputError) << bad;
  try {
    parseSourceSpec("webcam:0");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown kind 'webcam'"), std::string::npos);
  }
}

}  // namespace
}  // namespace fslab::capture

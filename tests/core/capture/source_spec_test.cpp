#include "core/capture/source_spec.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace fslab {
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

// The CLI's record options and the app's live dialog share CaptureRequest: each setting
// lands in the backend option it names, bad values are refused by name, and the JSON the
// app remembers reads back to the same request.
TEST(CaptureRequest, SettingsReachTheBackendsAndRoundTrip) {
  CaptureRequest r;
  r.source = "aravis-mixed:Aravis-Fake-GV01";
  r.swap_fields = true;
  r.width = 1280, r.height = 1024, r.x = 8, r.y = 4;
  r.fps = 25, r.pixel_format = "Mono16", r.exposure_us = 5000, r.gain = 3.5, r.packet_size = 8192;
  r.trigger = "software", r.tolerance_ms = 2.5, r.realtime = true;
  EXPECT_EQ(r.check().kind, SourceSpec::Kind::AravisMixed);
  const SourceOptions o = r.options();
  EXPECT_TRUE(o.swap_fields);
  EXPECT_EQ(o.aravis.width, 1280);
  EXPECT_EQ(o.aravis.height, 1024);
  EXPECT_EQ(o.aravis.x, 8);
  EXPECT_EQ(o.aravis.y, 4);
  EXPECT_EQ(o.aravis.fps, 25);
  EXPECT_EQ(o.aravis.pixel_format, "Mono16");
  EXPECT_EQ(o.aravis.exposure_us, 5000);
  EXPECT_EQ(o.aravis.gain, 3.5);
  EXPECT_EQ(o.aravis.packet_size, 8192);
  EXPECT_TRUE(o.aravis.software_trigger);
  EXPECT_EQ(o.v4l2.fourcc, "Mono16");
  EXPECT_EQ(o.v4l2.width, 1280);
  EXPECT_EQ(o.v4l2.fps, 25);
  EXPECT_EQ(o.camera.pairing_tolerance_ns, 2'500'000);
  EXPECT_TRUE(o.replay.realtime);
  EXPECT_EQ(o.synthetic.fps, 25);

  const CaptureRequest back = CaptureRequest::fromJson(r.toJson());
  EXPECT_EQ(back.toJson(), r.toJson());
  EXPECT_EQ(CaptureRequest::fromJson(nlohmann::json::object()).toJson(), CaptureRequest{}.toJson());
  EXPECT_THROW(CaptureRequest::fromJson({{"width", "wide"}}), InputError);
  EXPECT_THROW(CaptureRequest::fromJson(nlohmann::json::array()), InputError);

  auto refused = [&](auto change, const std::string& named) {
    CaptureRequest bad = r;
    change(bad);
    try {
      bad.check();
      ADD_FAILURE() << named << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
    }
  };
  refused([](CaptureRequest& b) { b.width = -1; }, "width");
  refused([](CaptureRequest& b) { b.fps = NAN; }, "fps");
  refused([](CaptureRequest& b) { b.exposure_us = -5; }, "exposure");
  refused([](CaptureRequest& b) { b.gain = INFINITY; }, "gain");
  refused([](CaptureRequest& b) { b.trigger = "hardware"; }, "trigger 'hardware'");
  refused([](CaptureRequest& b) { b.source = "webcam:0"; }, "unknown kind 'webcam'");
}

}  // namespace
}  // namespace fslab

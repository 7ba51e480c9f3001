#include <mesotile/core/log.h>

#include <gtest/gtest.h>

using namespace mesotile;

TEST(Log, CaptureSeesEveryLevelWithItsName) {
  log::Capture capture;
  log::debug("d ", 1);
  log::info("i ", 2.5);
  log::warn("w");
  log::error("e");
  EXPECT_EQ(capture.text(), "debug: d 1\ninfo: i 2.5\nwarning: w\nerror: e\n");
}

TEST(Log, ThresholdDropsLowerLevels) {
  log::Capture capture;
  log::set_threshold(log::Level::Warn);
  log::info("hidden");
  log::warn("shown");
  EXPECT_FALSE(capture.contains("hidden"));
  EXPECT_TRUE(capture.contains("shown"));
}

TEST(Log, CaptureRestoresThePreviousSink) {
  std::string outer;
  auto previous = log::set_sink([&](log::Level, std::string_view m) { outer += m; });
  { log::Capture capture; log::info("inner"); }
  log::info("outer");
  log::set_sink(std::move(previous));
  EXPECT_EQ(outer, "outer");
}

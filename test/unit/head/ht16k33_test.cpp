// The HT16K33's RAM layout and the adapter's bytes as the emulated chip receives them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "app/robogame-rig/emulators/head/emulated_head.hpp"
#include "hal/head/head_display.hpp"
#include "hal/head/ht16k33.hpp"

namespace robogame::hal::head {
namespace {

std::string socket_path(const char* name) {
  return "/tmp/robogame-head-test-" + std::to_string(::getpid()) + "-" + name + ".sock";
}

TEST(Ht16k33, RowYIsTwoRamBytesLowColumnsFirst) {
  face::Bitmap b{};
  b[0] = 0x0001;  // row 0, column 0: COM0, ROW0
  b[3] = 0x8100;  // row 3, columns 8 and 15: COM3, ROW8 and ROW15
  const Ram ram = ram_from_bitmap(b);
  EXPECT_EQ(ram[0], 0x01);
  EXPECT_EQ(ram[1], 0x00);
  EXPECT_EQ(ram[6], 0x00);
  EXPECT_EQ(ram[7], 0x81);
  EXPECT_EQ(bitmap_from_ram(ram), b);
  const auto w = ram_write(b);
  EXPECT_EQ(w.size(), 17U);
  EXPECT_EQ(w[0], 0x00);
  EXPECT_EQ(w[8], 0x81);
}

TEST(HeadDisplay, SetsTheChipUpAndWritesTheRamInOneTransaction) {
  std::string error;
  const std::string path = socket_path("setup");
  auto chip = rig::EmulatedHead::listen(path, error);
  ASSERT_TRUE(chip) << error;
  HeadParams p;
  p.device = "unix:" + path;
  p.brightness = 5;
  HeadDisplay head(p);
  ASSERT_TRUE(head.open()) << head.error();
  chip->step();
  EXPECT_TRUE(chip->registers().oscillator_on);
  EXPECT_TRUE(chip->registers().display_on);
  EXPECT_EQ(chip->registers().blink, 0);
  EXPECT_EQ(chip->registers().dimming, 5);
  EXPECT_EQ(chip->shown(), face::Bitmap{});
  EXPECT_EQ(chip->counters().transactions, 4U);

  face::Bitmap b{};
  b[7] = 0xF00F;
  ASSERT_TRUE(head.show(b));
  EXPECT_TRUE(head.written());
  chip->step();
  EXPECT_EQ(chip->counters().transactions, 5U);
  EXPECT_EQ(chip->shown(), b);

  head.close();
  chip->step();
  EXPECT_FALSE(chip->registers().oscillator_on) << "closed: standby";
  EXPECT_EQ(chip->shown(), face::Bitmap{});
}

TEST(HeadDisplay, AMissingDeviceIsOneErrorLine) {
  HeadParams p;
  p.device = "/nonexistent/i2c-9";
  HeadDisplay head(p);
  EXPECT_FALSE(head.open());
  EXPECT_FALSE(head.is_open());
  EXPECT_STREQ(
      head.error(),
      "head '/nonexistent/i2c-9': open (is i2c-dev loaded and the bus enabled?): No such file or directory");
  p.device = "unix:" + socket_path("nobody");
  HeadDisplay rig_head(p);
  EXPECT_FALSE(rig_head.open());
  EXPECT_NE(std::string(rig_head.error()).find("is the rig running?"), std::string::npos);
  EXPECT_FALSE(rig_head.show(face::Bitmap{}));
}

}  // namespace
}  // namespace robogame::hal::head

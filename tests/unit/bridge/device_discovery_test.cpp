// find_mbot_device on fake /dev and /sys trees laid out as Linux lays out a cdc-acm composite
// device: /sys/class/tty/ttyACMn/device -> .../usbN/N-1/N-1:1.I (bInterfaceNumber), whose
// parent holds idVendor and idProduct.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "botlab/bridge/device_discovery.hpp"
#include "tests/support/test_paths.hpp"

namespace fs = std::filesystem;
using botlab::bridge::find_mbot_device;
using botlab::bridge::MbotDeviceQuery;

namespace {

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text << "\n";
}

class FakeHost : public ::testing::Test {
 protected:
  void SetUp() override {
    root = botlab::test::scratch_dir("device_discovery");
    fs::remove_all(root);
    fs::create_directories(root / "dev");
    fs::create_directories(root / "sys" / "class" / "tty");
    query.dev_root = root / "dev";
    query.sysfs_root = root / "sys";
  }
  void TearDown() override { fs::remove_all(root); }

  // A USB device with the given ids at sysfs path devices/<name>, one tty per interface.
  void usb_device(const std::string& name, const std::string& vid, const std::string& pid) {
    const fs::path d = root / "sys" / "devices" / "pci0" / "usb1" / name;
    write(d / "idVendor", vid);
    write(d / "idProduct", pid);
  }
  void tty(const std::string& tty_name, const std::string& usb_name, int interface_number) {
    const fs::path itf =
        root / "sys" / "devices" / "pci0" / "usb1" / usb_name / (usb_name + ":1." + std::to_string(interface_number));
    char number[3];
    std::snprintf(number, sizeof number, "%02x", interface_number);
    write(itf / "bInterfaceNumber", number);
    fs::create_directories(itf / "tty" / tty_name);
    const fs::path cls = root / "sys" / "class" / "tty" / tty_name;
    fs::create_directories(cls);
    fs::create_directory_symlink(itf, cls / "device");
    write(root / "dev" / tty_name, "");
  }

  fs::path root;
  MbotDeviceQuery query;
};

TEST_F(FakeHost, PrefersTheUdevName) {
  usb_device("1-1", "2e8a", "000b");
  tty("ttyACM0", "1-1", 0);
  tty("ttyACM1", "1-1", 2);
  write(root / "dev" / "mbot_lcm", "");
  const auto found = find_mbot_device(query);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->path, root / "dev" / "mbot_lcm");
}

TEST_F(FakeHost, FindsInterfaceTwoOfTheBoardNotItsConsoleNorOtherDevices) {
  usb_device("1-2", "10c4", "ea60");  // the lidar's CP210x
  tty("ttyUSB0", "1-2", 0);
  usb_device("1-1", "2e8a", "000b");
  tty("ttyACM0", "1-1", 0);           // the board's console
  tty("ttyACM1", "1-1", 2);           // the board's data port
  usb_device("1-3", "2e8a", "000a");  // a plain Pico (one CDC) is not the board
  tty("ttyACM2", "1-3", 2);
  fs::create_directories(root / "sys" / "class" / "tty" / "tty0");  // no device link
  const auto found = find_mbot_device(query);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->path, root / "dev" / "ttyACM1");
  EXPECT_NE(found->reason.find("2e8a:000b interface 2"), std::string::npos) << found->reason;
}

TEST_F(FakeHost, TakesTheFirstBoardInNaturalOrderAndMatchesIdsCaseInsensitively) {
  usb_device("1-4", "2E8A", "000B");
  tty("ttyACM10", "1-4", 2);
  usb_device("1-5", "2e8a", "000b");
  tty("ttyACM9", "1-5", 2);
  const auto found = find_mbot_device(query);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->path, root / "dev" / "ttyACM9");
}

TEST_F(FakeHost, NothingWhenNoBoardIsPluggedIn) {
  usb_device("1-1", "2e8a", "000b");
  tty("ttyACM0", "1-1", 0);  // console only (a different interface layout)
  EXPECT_FALSE(find_mbot_device(query).has_value());
  query.sysfs_root = root / "no-such-sys";
  EXPECT_FALSE(find_mbot_device(query).has_value());
}

TEST_F(FakeHost, UnreadableOrMalformedAttributesAreNotMatches) {
  usb_device("1-1", "2e8a", "000b");
  tty("ttyACM0", "1-1", 2);
  write(root / "sys" / "devices" / "pci0" / "usb1" / "1-1" / "1-1:1.2" / "bInterfaceNumber", "zz");
  EXPECT_FALSE(find_mbot_device(query).has_value());
}

TEST(NaturalNameLess, OrdersTrailingNumbersNumerically) {
  using botlab::bridge::natural_name_less;
  EXPECT_TRUE(natural_name_less("ttyACM2", "ttyACM10"));
  EXPECT_FALSE(natural_name_less("ttyACM10", "ttyACM2"));
  EXPECT_TRUE(natural_name_less("ttyACM0", "ttyUSB0"));
  EXPECT_FALSE(natural_name_less("ttyACM1", "ttyACM1"));
}

}  // namespace

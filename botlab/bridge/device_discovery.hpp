// Finding the MBot control board's serial protocol port on a Linux host, as the MBot's udev rules
// (mbot_sys_utils udev_rules/50-mbot.rules) name it: /dev/mbot_lcm when that link exists, else
// the first tty (in natural name order: ttyACM2 before ttyACM10) whose sysfs device is USB
// interface 2 of a device with VID:PID 2e8a:000b (the board's data CDC function; interface 0 is
// its text console). sysfs layout: /sys/class/tty/NAME/device -> the USB interface directory
// (bInterfaceNumber "02"), whose parent is the USB device (idVendor "2e8a", idProduct "000b").
// No hardware access, no LCM: the roots are parameters, so tests run on a fake tree.
#ifndef BOTLAB_BRIDGE_DEVICE_DISCOVERY_HPP
#define BOTLAB_BRIDGE_DEVICE_DISCOVERY_HPP

#include <filesystem>
#include <optional>
#include <string>

namespace botlab::bridge {

struct MbotDeviceQuery {
  std::filesystem::path dev_root = "/dev";
  std::filesystem::path sysfs_root = "/sys";
  std::string vid = "2e8a";
  std::string pid = "000b";
  int interface_number = 2;
};

struct FoundDevice {
  std::filesystem::path path;  // what to open, e.g. /dev/mbot_lcm or /dev/ttyACM1
  std::string reason;          // how it was found, for the log line
};

// The board's protocol port, or nothing if neither rule finds one.
std::optional<FoundDevice> find_mbot_device(const MbotDeviceQuery& query = {});

// "ttyACM2" < "ttyACM10": equal prefixes compare by their trailing numbers.
bool natural_name_less(const std::string& a, const std::string& b);

}  // namespace botlab::bridge

#endif

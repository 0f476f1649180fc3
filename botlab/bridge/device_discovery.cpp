#include "botlab/bridge/device_discovery.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <system_error>
#include <vector>

namespace botlab::bridge {
namespace fs = std::filesystem;

namespace {

// The first line of a sysfs attribute file, without surrounding whitespace; empty if unreadable.
std::string read_attribute(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line)) return {};
  const auto first = line.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = line.find_last_not_of(" \t\r\n");
  return line.substr(first, last - first + 1);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::pair<std::string, long> split_number(const std::string& s) {
  size_t i = s.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(s[i - 1]))) --i;
  if (i == s.size() || s.size() - i > 9) return {s, -1};
  return {s.substr(0, i), std::stol(s.substr(i))};
}

bool is_wanted_interface(const fs::path& tty_dir, const MbotDeviceQuery& q) {
  std::error_code ec;
  const fs::path interface_dir = fs::canonical(tty_dir / "device", ec);
  if (ec) return false;  // not a device-backed tty (e.g. a virtual console)
  const std::string number = read_attribute(interface_dir / "bInterfaceNumber");
  if (number.empty()) return false;
  int value = -1;
  try {
    value = std::stoi(number, nullptr, 16);
  } catch (const std::exception&) {
    return false;
  }
  if (value != q.interface_number) return false;
  const fs::path usb_device = interface_dir.parent_path();
  return lower(read_attribute(usb_device / "idVendor")) == lower(q.vid) &&
         lower(read_attribute(usb_device / "idProduct")) == lower(q.pid);
}

}  // namespace

bool natural_name_less(const std::string& a, const std::string& b) {
  const auto [pa, na] = split_number(a);
  const auto [pb, nb] = split_number(b);
  if (pa == pb && na >= 0 && nb >= 0 && na != nb) return na < nb;
  return a < b;
}

std::optional<FoundDevice> find_mbot_device(const MbotDeviceQuery& q) {
  std::error_code ec;
  const fs::path udev_link = q.dev_root / "mbot_lcm";
  if (fs::exists(udev_link, ec)) return FoundDevice{udev_link, "the MBot udev rule's name"};
  const fs::path tty_class = q.sysfs_root / "class" / "tty";
  std::vector<std::string> names;
  for (fs::directory_iterator it(tty_class, ec), end; !ec && it != end; it.increment(ec)) {
    names.push_back(it->path().filename().string());
  }
  std::sort(names.begin(), names.end(), natural_name_less);
  for (const std::string& name : names) {
    if (is_wanted_interface(tty_class / name, q)) {
      return FoundDevice{q.dev_root / name, "USB " + q.vid + ":" + q.pid + " interface " +
                                                std::to_string(q.interface_number) + " (" +
                                                (tty_class / name).string() + ")"};
    }
  }
  return std::nullopt;
}

}  // namespace botlab::bridge

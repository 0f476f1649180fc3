// The firmware's USB device logic driven as a host drives it: descriptors checked field by
// field against the stock MBot ids, Linux's enumeration sequence, CDC requests, and every kind
// of request the device must refuse with a STALL (after which the next SETUP works again).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "mbot_usb/descriptors.h"
#include "mbot_usb/device.h"

namespace {

struct Transfer {
  bool stalled = false;
  std::vector<uint8_t> data;  // IN data stage as received
  int packets = 0;            // IN data packets (incl. a zero-length one)
  bool status_done = false;
};

std::vector<uint8_t> setup_bytes(uint8_t type, uint8_t req, uint16_t value, uint16_t index, uint16_t length) {
  return {type,
          req,
          uint8_t(value & 0xFF),
          uint8_t(value >> 8),
          uint8_t(index & 0xFF),
          uint8_t(index >> 8),
          uint8_t(length & 0xFF),
          uint8_t(length >> 8)};
}

// A host's control transfer: SETUP, data stage (IN, or OUT from `out`), status stage, with the
// PID checks a host's controller makes.
Transfer control(mbot_usb_device_t& d, uint8_t type, uint8_t req, uint16_t value, uint16_t index, uint16_t length,
                 const std::vector<uint8_t>& out = {}) {
  Transfer t;
  const auto raw = setup_bytes(type, req, value, index, length);
  mbot_usb_ep0_action_t a = mbot_usb_on_setup(&d, raw.data());
  uint8_t expect_pid = 1;
  size_t out_sent = 0;
  for (int guard = 0; guard < 64; ++guard) {
    if (a.kind == MBOT_USB_EP0_STALL) {
      t.stalled = true;
      return t;
    }
    if (a.kind == MBOT_USB_EP0_NONE) return t;
    if (a.kind == MBOT_USB_EP0_SEND) {
      EXPECT_LE(a.len, 64u);
      if (d.ep0 == MBOT_USB_EP0_STATUS_IN) {
        EXPECT_EQ(a.len, 0u) << "status stage is zero-length";
        EXPECT_EQ(a.pid, 1u) << "status stage is DATA1";
        a = mbot_usb_on_ep0_in_done(&d);
        t.status_done = true;
        continue;
      }
      EXPECT_EQ(a.pid, expect_pid) << "data stage PIDs alternate from DATA1";
      expect_pid ^= 1;
      t.data.insert(t.data.end(), a.data, a.data + a.len);
      t.packets += 1;
      a = mbot_usb_on_ep0_in_done(&d);
      continue;
    }
    // RECEIVE: either our OUT data stage or the IN transfer's status stage.
    if (d.ep0 == MBOT_USB_EP0_STATUS_OUT) {
      EXPECT_EQ(a.pid, 1u);
      a = mbot_usb_on_ep0_out_done(&d, nullptr, 0);
      t.status_done = true;
      continue;
    }
    const size_t n = std::min<size_t>(64, out.size() - out_sent);
    a = mbot_usb_on_ep0_out_done(&d, out.data() + out_sent, n);
    out_sent += n;
  }
  ADD_FAILURE() << "control transfer did not finish";
  return t;
}

constexpr uint8_t kIn = 0x80;
constexpr uint8_t kOut = 0x00;
constexpr uint8_t kClassItf = 0x21;
constexpr uint8_t kClassItfIn = 0xA1;

std::string ascii_of_string_descriptor(const std::vector<uint8_t>& d) {
  std::string s;
  for (size_t i = 2; i + 1 < d.size(); i += 2) {
    EXPECT_EQ(d[i + 1], 0) << "ASCII in UTF-16LE";
    s.push_back(char(d[i]));
  }
  return s;
}

class UsbDevice : public ::testing::Test {
 protected:
  void SetUp() override { mbot_usb_device_init(&d); }

  // Linux's sequence up to a configured device (drivers/usb/core/hub.c, message.c).
  void enumerate() {
    mbot_usb_on_bus_reset(&d);
    Transfer t = control(d, kIn, 6, 0x0100, 0, 64);
    ASSERT_EQ(t.data.size(), 18u);
    mbot_usb_on_bus_reset(&d);
    t = control(d, kOut, 5, 7, 0, 0);
    ASSERT_TRUE(t.status_done);
    ASSERT_EQ(d.address, 7);
    ASSERT_EQ(control(d, kIn, 6, 0x0100, 0, 18).data.size(), 18u);
    ASSERT_EQ(control(d, kIn, 6, 0x0200, 0, 9).data.size(), 9u);
    ASSERT_EQ(control(d, kIn, 6, 0x0200, 0, 141).data.size(), 141u);
    ASSERT_FALSE(control(d, kOut, 9, 1, 0, 0).stalled);
    ASSERT_TRUE(mbot_usb_configured(&d));
  }

  mbot_usb_device_t d{};
};

TEST(UsbDescriptors, DeviceDescriptorHasTheStockIds) {
  const uint8_t* dd = mbot_usb_device_descriptor();
  EXPECT_EQ(dd[0], 18);
  EXPECT_EQ(dd[1], 1);
  EXPECT_EQ(dd[2] | (dd[3] << 8), 0x0200);
  EXPECT_EQ(dd[4], 0xEF);  // composite with interface association
  EXPECT_EQ(dd[5], 0x02);
  EXPECT_EQ(dd[6], 0x01);
  EXPECT_EQ(dd[7], 64);
  EXPECT_EQ(dd[8] | (dd[9] << 8), 0x2E8A);
  EXPECT_EQ(dd[10] | (dd[11] << 8), 0x000B);
  EXPECT_EQ(dd[17], 1);
  EXPECT_STREQ(mbot_usb_string_text(dd[14]), "Raspberry Pi");
  EXPECT_STREQ(mbot_usb_string_text(dd[15]), "Pico");
  EXPECT_NE(mbot_usb_string_text(dd[16]), nullptr);
}

TEST(UsbDescriptors, ConfigurationIsTwoCdcAcmFunctionsOnInterfaces0123) {
  const uint8_t* c = mbot_usb_config_descriptor();
  const size_t total = size_t(c[2] | (c[3] << 8));
  ASSERT_EQ(total, size_t(MBOT_USB_CONFIG_DESC_BYTES));
  EXPECT_EQ(c[4], 4);  // interfaces
  EXPECT_EQ(c[5], 1);
  EXPECT_EQ(c[7] & 0x80, 0x80);
  struct Itf {
    int number, cls, sub, eps, str;
  };
  std::vector<Itf> itfs;
  std::vector<std::pair<int, int>> iads;  // first interface, count
  std::vector<std::pair<int, int>> eps;   // address, attributes
  std::vector<int> union_masters;
  for (size_t i = 9; i < total;) {
    const uint8_t len = c[i];
    ASSERT_GE(len, 2u) << "descriptor at " << i;
    ASSERT_LE(i + len, total);
    switch (c[i + 1]) {
      case 11:
        ASSERT_EQ(len, 8);
        iads.emplace_back(c[i + 2], c[i + 3]);
        EXPECT_EQ(c[i + 4], 0x02);  // CDC
        EXPECT_EQ(c[i + 5], 0x02);  // ACM
        break;
      case 4:
        ASSERT_EQ(len, 9);
        itfs.push_back({c[i + 2], c[i + 5], c[i + 6], c[i + 4], c[i + 8]});
        break;
      case 5:
        ASSERT_EQ(len, 7);
        eps.emplace_back(c[i + 2], c[i + 3]);
        break;
      case 0x24:
        if (c[i + 2] == 0x06) union_masters.push_back(c[i + 3]);
        break;
      default: ADD_FAILURE() << "unexpected descriptor type " << int(c[i + 1]);
    }
    i += len;
  }
  ASSERT_EQ(iads, (std::vector<std::pair<int, int>>{{0, 2}, {2, 2}}));
  ASSERT_EQ(itfs.size(), 4u);
  for (int f = 0; f < 2; ++f) {
    const Itf& comm = itfs[size_t(2 * f)];
    const Itf& data = itfs[size_t(2 * f + 1)];
    EXPECT_EQ(comm.number, 2 * f);
    EXPECT_EQ(comm.cls, 0x02);
    EXPECT_EQ(comm.sub, 0x02);
    EXPECT_EQ(comm.eps, 1);
    EXPECT_STREQ(mbot_usb_string_text(uint8_t(comm.str)), "Board CDC 2x");
    EXPECT_EQ(data.number, 2 * f + 1);
    EXPECT_EQ(data.cls, 0x0A);
    EXPECT_EQ(data.eps, 2);
  }
  EXPECT_EQ(union_masters, (std::vector<int>{0, 2}));
  EXPECT_EQ(eps, (std::vector<std::pair<int, int>>{{0x81, 3}, {0x02, 2}, {0x82, 2}, {0x83, 3}, {0x04, 2}, {0x84, 2}}));
}

TEST(UsbDescriptors, StringsAreUtf16WithLanguageTable) {
  uint8_t buf[64];
  ASSERT_EQ(mbot_usb_string_descriptor(0, buf, sizeof buf), 4u);
  EXPECT_EQ(buf[2] | (buf[3] << 8), 0x0409);
  const size_t n = mbot_usb_string_descriptor(MBOT_USB_STR_CDC, buf, sizeof buf);
  ASSERT_EQ(n, 2u + 2u * 12u);
  EXPECT_EQ(ascii_of_string_descriptor(std::vector<uint8_t>(buf, buf + n)), "Board CDC 2x");
  EXPECT_EQ(mbot_usb_string_descriptor(9, buf, sizeof buf), 0u);
  EXPECT_EQ(mbot_usb_string_descriptor(MBOT_USB_STR_CDC, buf, 10), 0u) << "too small: nothing";
}

TEST_F(UsbDevice, EnumeratesAsLinuxDoes) {
  enumerate();
  Transfer cfg = control(d, kIn, 6, 0x0200, 0, 255);
  EXPECT_EQ(cfg.data.size(), 141u);
  EXPECT_EQ(cfg.packets, 3) << "64 + 64 + 13";
  EXPECT_TRUE(cfg.status_done);
  EXPECT_EQ(control(d, kIn, 6, 0x0200, 0, 128).packets, 2) << "exactly wLength: no ZLP";
  EXPECT_EQ(ascii_of_string_descriptor(control(d, kIn, 6, 0x0304, 0x0409, 255).data), "Board CDC 2x");
  EXPECT_EQ(control(d, kIn, 8, 0, 0, 1).data, std::vector<uint8_t>{1});
  EXPECT_EQ(control(d, kIn, 0, 0, 0, 2).data, (std::vector<uint8_t>{0, 0}));
  EXPECT_EQ(d.stats.stalled_requests, 0u);
}

TEST_F(UsbDevice, AddressAppliesAfterTheStatusStage) {
  mbot_usb_on_bus_reset(&d);
  const auto raw = setup_bytes(kOut, 5, 42, 0, 0);
  mbot_usb_ep0_action_t a = mbot_usb_on_setup(&d, raw.data());
  ASSERT_EQ(a.kind, MBOT_USB_EP0_SEND);
  EXPECT_EQ(d.address, 0) << "still answering at address 0 during the status stage";
  mbot_usb_on_ep0_in_done(&d);
  EXPECT_EQ(d.address, 42);
}

TEST_F(UsbDevice, CdcLineCodingAndControlLines) {
  enumerate();
  EXPECT_FALSE(mbot_usb_dtr(&d, MBOT_USB_CDC_DATA));
  d.changes = 0;
  ASSERT_TRUE(control(d, kClassItf, 0x22, 0x3, 2, 0).status_done);
  EXPECT_TRUE(mbot_usb_dtr(&d, MBOT_USB_CDC_DATA));
  EXPECT_FALSE(mbot_usb_dtr(&d, MBOT_USB_CDC_CONSOLE));
  EXPECT_NE(d.changes & MBOT_USB_CHANGED_LINES, 0u);
  const std::vector<uint8_t> coding = {0x00, 0x10, 0x0E, 0x00, 0, 0, 8};  // 921600 8N1
  ASSERT_TRUE(control(d, kClassItf, 0x20, 0, 2, 7, coding).status_done);
  EXPECT_EQ(d.cdc[1].coding.baud, 921600u);
  EXPECT_EQ(control(d, kClassItfIn, 0x21, 0, 2, 7).data, coding);
  EXPECT_EQ(control(d, kClassItfIn, 0x21, 0, 0, 7).data, (std::vector<uint8_t>{0x00, 0xC2, 0x01, 0x00, 0, 0, 8}))
      << "the console keeps its own (default 115200 8N1)";
  ASSERT_TRUE(control(d, kClassItf, 0x23, 100, 0, 0).status_done);
  EXPECT_EQ(d.cdc[0].breaks, 1u);
}

TEST_F(UsbDevice, ResetAndConfigurationZeroDropTheHost) {
  enumerate();
  control(d, kClassItf, 0x22, 0x1, 2, 0);
  ASSERT_TRUE(mbot_usb_dtr(&d, 1));
  d.changes = 0;
  ASSERT_TRUE(control(d, kOut, 9, 0, 0, 0).status_done);
  EXPECT_FALSE(mbot_usb_configured(&d));
  EXPECT_FALSE(mbot_usb_dtr(&d, 1));
  EXPECT_NE(d.changes & MBOT_USB_CHANGED_CONFIGURATION, 0u);
  EXPECT_TRUE(control(d, kClassItf, 0x22, 0x1, 2, 0).stalled) << "no class requests unconfigured";
  ASSERT_FALSE(control(d, kOut, 9, 1, 0, 0).stalled);
  control(d, kClassItf, 0x22, 0x1, 2, 0);
  mbot_usb_on_bus_reset(&d);
  EXPECT_EQ(d.address, 0);
  EXPECT_FALSE(mbot_usb_configured(&d));
  EXPECT_FALSE(mbot_usb_dtr(&d, 1));
  EXPECT_EQ(d.stats.bus_resets, 3u);
  enumerate();  // re-enumeration works
  EXPECT_EQ(d.stats.configurations, 3u);
}

TEST_F(UsbDevice, UnsupportedAndMalformedRequestsStallAndTheNextSetupWorks) {
  enumerate();
  struct Case {
    const char* what;
    uint8_t type, req;
    uint16_t value, index, length;
  };
  const Case cases[] = {
      {"device qualifier (full speed only)", kIn, 6, 0x0600, 0, 10},
      {"other speed configuration", kIn, 6, 0x0700, 0, 9},
      {"string index 9", kIn, 6, 0x0309, 0x0409, 255},
      {"configuration index 1", kIn, 6, 0x0201, 0, 9},
      {"descriptor type 0x22 (HID report)", kIn, 6, 0x2200, 0, 64},
      {"GET_DESCRIPTOR sent as OUT", kOut, 6, 0x0100, 0, 18},
      {"SET_ADDRESS 200", kOut, 5, 200, 0, 0},
      {"SET_ADDRESS with a data stage", kOut, 5, 3, 0, 4},
      {"SET_CONFIGURATION 2", kOut, 9, 2, 0, 0},
      {"remote wakeup (not offered)", kOut, 3, 1, 0, 0},
      {"test mode", kOut, 3, 2, 0, 0},
      {"SET_DESCRIPTOR", kOut, 7, 0x0100, 0, 18},
      {"vendor request", 0xC0, 1, 0, 0, 4},
      {"reserved type", 0x60, 1, 0, 0, 0},
      {"unknown standard request 13", kIn, 13, 0, 0, 2},
      {"interface 4 does not exist", 0x81, 0, 0, 4, 2},
      {"alternate setting 1", 0x01, 11, 1, 0, 0},
      {"endpoint 0x85 does not exist", 0x82, 0, 0, 0x85, 2},
      {"endpoint 0x01 (notification is IN only)", 0x02, 3, 0, 0x01, 0},
      {"class request to the data interface", kClassItf, 0x22, 1, 3, 0},
      {"class request to the device", 0x20, 0x22, 1, 0, 0},
      {"unknown class request 0x40", kClassItf, 0x40, 0, 0, 0},
      {"SET_LINE_CODING of 5 bytes", kClassItf, 0x20, 0, 2, 5},
      {"control lines beyond DTR/RTS", kClassItf, 0x22, 0x7, 2, 0},
  };
  uint32_t stalls = 0;
  for (const Case& c : cases) {
    EXPECT_TRUE(control(d, c.type, c.req, c.value, c.index, c.length).stalled) << c.what;
    ++stalls;
    EXPECT_EQ(control(d, kIn, 6, 0x0100, 0, 18).data.size(), 18u) << "after " << c.what;
  }
  EXPECT_EQ(d.stats.stalled_requests, stalls);
  // A data stage with a bad line coding is refused at its end.
  EXPECT_TRUE(control(d, kClassItf, 0x20, 0, 2, 7, {0, 0x10, 0x0E, 0, 0, 0, 9}).stalled);
  EXPECT_TRUE(control(d, kClassItf, 0x20, 0, 2, 7, {0, 0, 0, 0, 0, 0, 8}).stalled) << "baud 0";
  EXPECT_EQ(d.cdc[1].coding.baud, 115200u) << "unchanged";
  EXPECT_TRUE(mbot_usb_configured(&d));
}

TEST_F(UsbDevice, EndpointHaltIsSetReportedAndCleared) {
  enumerate();
  d.changes = 0;
  ASSERT_TRUE(control(d, 0x02, 3, 0, 0x84, 0).status_done);
  EXPECT_TRUE(mbot_usb_halted(&d, 4, true));
  EXPECT_EQ(control(d, 0x82, 0, 0, 0x84, 2).data, (std::vector<uint8_t>{1, 0}));
  EXPECT_EQ(control(d, 0x82, 0, 0, 0x04, 2).data, (std::vector<uint8_t>{0, 0}));
  ASSERT_TRUE(control(d, 0x02, 1, 0, 0x84, 0).status_done);
  EXPECT_FALSE(mbot_usb_halted(&d, 4, true));
  EXPECT_NE(d.changes & MBOT_USB_CHANGED_HALT, 0u);
  EXPECT_EQ(d.halt_changed, 1u << (16 + 4));
}

}  // namespace

#pragma once
// The far end of a pseudo-terminal pair standing in for the MBot board: the bridge opens the
// terminal side through a symlink (the "device path"), the fake firmware reads and writes the
// controlling side with the protocol library. Unplugging closes both sides and removes the
// symlink; a new FakeFirmware at the same path is the board plugged back in.
#include <string>
#include <vector>

#include "mbot_protocol/messages.h"
#include "mbot_protocol/parser.h"

namespace botlab::bridge::testing {

struct Frame {
  uint16_t topic = 0;
  std::vector<uint8_t> payload;
};

class FakeFirmware {
 public:
  explicit FakeFirmware(std::string device_path);
  FakeFirmware(const FakeFirmware&) = delete;
  FakeFirmware& operator=(const FakeFirmware&) = delete;
  ~FakeFirmware();

  // Closes both sides and removes the symlink; a second call does nothing.
  void unplug();
  bool plugged() const { return master_ >= 0; }

  // Writes all bytes to the link (waiting for room, up to 5 s; fails the test if it cannot).
  void write(const std::vector<uint8_t>& bytes);
  void send_frame(uint16_t topic, const std::vector<uint8_t>& payload);
  template <class Msg>
  void send(uint16_t topic, const Msg& msg, size_t (*encode)(const Msg*, uint8_t*, size_t)) {
    std::vector<uint8_t> payload(MBOT_MSG_MAX_PAYLOAD_BYTES);
    payload.resize(encode(&msg, payload.data(), payload.size()));
    send_frame(topic, payload);
  }

  // Reads what the bridge wrote so far and parses it into received().
  void pump();
  const std::vector<Frame>& received() const { return received_; }
  size_t count(uint16_t topic) const;
  // The decoded payloads of every received frame of one topic.
  template <class Msg>
  std::vector<Msg> decoded(uint16_t topic, mbot_proto_status_t (*decode)(const uint8_t*, size_t, Msg*)) const {
    std::vector<Msg> out;
    for (const auto& f : received_) {
      Msg m;
      if (f.topic == topic && decode(f.payload.data(), f.payload.size(), &m) == MBOT_PROTO_OK) {
        out.push_back(m);
      }
    }
    return out;
  }

 private:
  std::string path_;
  int master_ = -1;
  int slave_ = -1;
  mbot_parser_t parser_;
  std::vector<Frame> received_;
};

}  // namespace botlab::bridge::testing

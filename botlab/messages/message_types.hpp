#pragma once
// Which BotLab message type a log event holds, recognised by its LCM fingerprint (the first 8
// bytes of the data, big-endian), and typed decoding.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <climits>
#include <vector>

#include "botlab/messages/log_file.hpp"

namespace botlab {

// Decodes an lcm-gen message; nullopt when the fingerprint differs or the bytes do not decode
// completely.
template <class Message>
std::optional<Message> decode_message(const std::vector<uint8_t>& data) {
  Message msg{};  // value-initialised: GCC 12 cannot always see that decode() sets every field
  if (data.size() < 8 || data.size() > static_cast<std::size_t>(INT32_MAX)) return std::nullopt;
  const int used = msg.decode(data.data(), 0, static_cast<int>(data.size()));
  if (used < 0 || static_cast<std::size_t>(used) != data.size()) return std::nullopt;
  return msg;
}

template <class Message>
std::vector<uint8_t> encode_message(const Message& msg) {
  std::vector<uint8_t> data(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(data.data(), 0, static_cast<int>(data.size()));
  return data;
}

struct MessageType {
  std::string_view name;  // lcm type name, e.g. "pose_xyt_t"
  uint64_t fingerprint = 0;
  bool starts_with_utime = false;  // first field is int64 utime [us]
  // True when the bytes decode completely as this type (fingerprint, lengths, no trailing bytes).
  bool (*decodes)(const std::vector<uint8_t>& data) = nullptr;
};

// Every message type this project defines (lcmtypes/), BotLab's and its own.
const std::vector<MessageType>& known_message_types();

// The types with this fingerprint: identical definitions share one (pose_xyt_t, odometry_t).
std::vector<const MessageType*> types_with_fingerprint(uint64_t fingerprint);

// The type BotLab publishes on a channel, or nullptr for channels the registry does not know.
const MessageType* expected_type_for_channel(std::string_view channel);

// Resolves a fingerprint to one type: the channel's expected type when it matches (so ODOMETRY
// reads as odometry_t), otherwise the first known type; nullptr when unknown.
const MessageType* identify_type(uint64_t fingerprint, std::string_view channel);

// "odometry_t", or "unknown 0x0123456789abcdef".
std::string type_display_name(uint64_t fingerprint, std::string_view channel);
std::string hex_fingerprint(uint64_t fingerprint);

std::optional<uint64_t> read_fingerprint(const std::vector<uint8_t>& data);
// The message's utime when its type is known and starts with one.
std::optional<int64_t> read_message_utime(const std::vector<uint8_t>& data);

}  // namespace botlab

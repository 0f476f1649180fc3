#pragma once
// Keeps a translator from hearing itself. When both directions run on one LCM, everything the
// translator publishes comes back to it (LCM delivers a publisher's own messages, and on
// MBOT_IMU, MBOT_ENCODERS and EXPLORATION_STATUS both sets share the channel); translating
// that again would loop forever. The filter remembers what was published, by channel and a
// 64-bit FNV-1a hash of the bytes, and recognises each remembered copy once when it returns.
// At most `capacity` copies are remembered, the oldest forgotten first (a transport that does
// not deliver to itself leaves them to age out).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace botlab::compat {

class EchoFilter {
 public:
  explicit EchoFilter(std::size_t capacity = 4096);

  // Remember one published copy.
  void published(const std::string& channel, const std::vector<uint8_t>& data);
  // True when these bytes on this channel are a remembered copy; that copy is then forgotten.
  bool take_echo(const std::string& channel, const std::vector<uint8_t>& data);

  std::size_t remembered() const { return entries_.size(); }
  uint64_t forgotten_unheard() const { return forgotten_unheard_; }  // pushed out by capacity

 private:
  struct Entry {
    std::string channel;
    uint64_t hash;
    std::size_t size;
  };
  std::size_t capacity_;
  std::deque<Entry> entries_;
  uint64_t forgotten_unheard_ = 0;
};

uint64_t fnv1a_64(const std::vector<uint8_t>& data);

}  // namespace botlab::compat

#include "botlab/compat/echo_filter.hpp"

#include <stdexcept>

namespace botlab::compat {

uint64_t fnv1a_64(const std::vector<uint8_t>& data) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (uint8_t b : data) {
    h ^= b;
    h *= 0x100000001b3ULL;
  }
  return h;
}

EchoFilter::EchoFilter(std::size_t capacity) : capacity_(capacity) {
  if (capacity_ == 0) throw std::invalid_argument("EchoFilter capacity must be positive");
}

void EchoFilter::published(const std::string& channel, const std::vector<uint8_t>& data) {
  if (entries_.size() == capacity_) {
    entries_.pop_front();
    ++forgotten_unheard_;
  }
  entries_.push_back({channel, fnv1a_64(data), data.size()});
}

bool EchoFilter::take_echo(const std::string& channel, const std::vector<uint8_t>& data) {
  if (entries_.empty()) return false;
  const uint64_t h = fnv1a_64(data);
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->hash == h && it->size == data.size() && it->channel == channel) {
      entries_.erase(it);
      return true;
    }
  }
  return false;
}

}  // namespace botlab::compat

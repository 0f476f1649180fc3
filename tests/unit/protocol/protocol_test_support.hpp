#pragma once
// Helpers for the protocol tests and the libFuzzer target: frame building, parsing whole byte
// streams, decoding by topic, and the parser's promises checked on any input.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mbot_protocol/parser.h"

namespace mbot_test {

using Bytes = std::vector<uint8_t>;

struct ParsedFrame {
  uint16_t topic = 0;
  Bytes payload;
  bool operator==(const ParsedFrame& o) const { return topic == o.topic && payload == o.payload; }
};

// The frame mbot_frame_encode makes; fails the calling test (via abort) if it refuses.
Bytes make_frame(uint16_t topic, const Bytes& payload);

// Feeds data in chunks of the given size (0: all at once) and collects every frame returned,
// following the parser's calling contract (call again on the rest after each frame).
std::vector<ParsedFrame> feed_chunked(mbot_parser_t& parser, const Bytes& data, size_t chunk);
inline std::vector<ParsedFrame> feed_all(mbot_parser_t& parser, const Bytes& data) {
  return feed_chunked(parser, data, 0);
}

// Decodes a payload with the decoder of its topic and encodes the result again. nullopt when
// the topic is unknown or the payload does not decode.
std::optional<Bytes> reencode_payload(uint16_t topic, const Bytes& payload);

// Runs the parser over data and checks every promise of parser.h and messages.h that holds for
// arbitrary input:
//  - held bytes stay below MBOT_FRAME_MAX_BYTES after every call;
//  - each returned frame is well formed (length within the maximum, valid checksums) and occurs
//    in the input, after the previous one;
//  - bytes_in == input length and bytes_in == returned frame bytes + skipped_bytes + held;
//  - unknown_topic counts exactly the returned frames with ids outside topics.h;
//  - feeding byte by byte, all at once, or in chunks derived from the data gives the same frames
//    and counters;
//  - a payload that decodes re-encodes to the same bytes.
// Returns "" when all hold, else what broke. stats (may be null) receives the counters.
std::string check_parser_promises(const uint8_t* data, size_t len, mbot_parser_stats_t* stats = nullptr);

}  // namespace mbot_test

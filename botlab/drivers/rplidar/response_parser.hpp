#pragma once
// The host end of the RPLidar byte stream: response descriptors, the single-packet answers
// (device info, health, sample rate, accessory-board flags) and the streams of SCAN nodes and
// EXPRESS_SCAN capsules. No I/O: bytes in, packets out, and a count of every byte.
//
// The owner says what it asked for (expect(type)) after sending a request; until the matching
// descriptor arrives, other bytes are skipped (stale data of an earlier scan, a reset banner).
// While no answer is expected, arriving bytes are counted as unsolicited and dropped.
//
// Resynchronisation. A node is checked on its own (S != !S, C = 1, angle <= 360 deg) and against
// the node before it (its angle no more than max_node_step_deg ahead or max_node_backstep_deg
// behind): a random 5 bytes pass both about 1% of the time. After a failed node the parser hunts
// byte by byte for resync_nodes consecutive nodes that pass and follow each other, and takes up
// the stream there. A capsule is checked by its sync nibbles and XOR checksum (a random 84 bytes
// pass once in 65536) and its start angle against the capsule before (max_capsule_step_deg);
// after a failure the parser slides byte by byte to the next capsule that passes. Every skipped
// byte is counted; each packet says whether it follows the previous one with nothing lost
// between them (`contiguous`), which the express decoder and the ray timing need.
#include <cstddef>
#include <cstdint>
#include <variant>
#include <vector>

#include "botlab/drivers/rplidar/protocol.hpp"

namespace botlab::rplidar {

struct ResponseParserOptions {
  double max_node_step_deg = 20.0;      // > 0: largest forward angle step between nodes
  double max_node_backstep_deg = 2.0;   // >= 0: tolerated backward jitter between nodes
  int resync_nodes = 3;                 // >= 2: nodes that must agree to re-acquire a lost stream
  double max_capsule_step_deg = 120.0;  // > 0: largest forward step between capsule start angles
  void check() const;                   // throws std::invalid_argument naming the field
};

struct NodePacket {
  MeasurementNode node;
  bool contiguous = false;  // the previous packet of this stream came right before it
};

struct CapsulePacket {
  Capsule capsule;
  bool contiguous = false;
};

using Response =
    std::variant<Descriptor, DeviceInfo, DeviceHealth, SampleRate, AccBoardFlags, NodePacket, CapsulePacket>;

struct ResponseParserStats {
  uint64_t bytes = 0;              // fed in
  uint64_t packet_bytes = 0;       // in descriptors and accepted packets
  uint64_t skipped_bytes = 0;      // dropped while hunting for a descriptor, node or capsule
  uint64_t unsolicited_bytes = 0;  // arrived while no answer was expected
  uint64_t abandoned_bytes = 0;    // held in the buffer when expect() or reset() was called
  uint64_t descriptors = 0;
  uint64_t unexpected_descriptors = 0;  // A5 5A with a type/length other than the one expected
  uint64_t single_responses = 0;
  uint64_t nodes = 0;
  uint64_t capsules = 0;
  uint64_t node_check_failures = 0;       // a node in the stream failed its own checks
  uint64_t node_continuity_failures = 0;  // a node that passed but did not follow the one before
  uint64_t capsule_sync_failures = 0;     // a capsule in the stream with wrong sync nibbles
  uint64_t capsule_checksum_failures = 0;
  uint64_t capsule_continuity_failures = 0;
  uint64_t resyncs = 0;  // a lost stream taken up again
  uint64_t losses() const {
    return node_check_failures + node_continuity_failures + capsule_sync_failures + capsule_checksum_failures +
           capsule_continuity_failures;
  }
};

class ResponseParser {
 public:
  explicit ResponseParser(ResponseParserOptions options = {});

  // The next bytes answer a request whose response has data type `type` (data_type::...).
  // Bytes still held from before are abandoned (counted).
  void expect(uint8_t type);
  // No answer is expected any more (after STOP, RESET, or on a new connection).
  void reset();
  bool expecting() const { return state_ != State::kIdle; }
  bool streaming() const { return state_ == State::kNodes || state_ == State::kCapsules; }

  // Appends every packet completed by these bytes to `out`: the expected descriptor, then its
  // answer or stream.
  void feed(const uint8_t* data, size_t len, std::vector<Response>& out);

  const ResponseParserStats& stats() const { return stats_; }
  size_t buffered() const { return buffer_.size() - pos_; }

 private:
  enum class State { kIdle, kAwaitDescriptor, kSingle, kNodes, kCapsules };
  void process(std::vector<Response>& out);
  bool process_descriptor(std::vector<Response>& out);
  bool process_single(std::vector<Response>& out);
  bool process_nodes(std::vector<Response>& out);
  bool process_capsules(std::vector<Response>& out);
  bool node_follows(uint16_t prev_q6, uint16_t next_q6) const;
  void skip(size_t n);
  void take(size_t n);

  ResponseParserOptions options_;
  uint16_t max_step_q6_ = 0;
  uint16_t max_backstep_q6_ = 0;
  uint16_t max_capsule_step_q6_ = 0;
  State state_ = State::kIdle;
  uint8_t expected_type_ = 0;
  Descriptor descriptor_;
  bool in_sync_ = true;
  bool contiguous_ = false;
  bool have_prev_angle_ = false;
  uint16_t prev_angle_q6_ = 0;
  std::vector<uint8_t> buffer_;
  size_t pos_ = 0;
  ResponseParserStats stats_;
};

}  // namespace botlab::rplidar

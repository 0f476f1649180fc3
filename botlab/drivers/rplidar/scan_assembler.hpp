#pragma once
// From measurement packets to whole revolutions with per-ray times. No I/O, no LCM.
//
// Revolutions. SCAN: a node with the start flag S begins a revolution. EXPRESS_SCAN: a sample
// whose interpolated angle is below the one before it begins a revolution (the protocol's rule),
// and a capsule with S set restarts the decoding. The revolution in progress when a scan starts
// (begun mid-turn) is dropped and counted, so every revolution handed out is a whole turn.
// Capsule i is decoded when capsule i+1 arrives (its angles need i+1's start angle); a capsule
// whose successor does not follow it directly (bytes lost between them) cannot be decoded and
// its 32 samples are dropped, counted.
//
// Ray times (SampleClock). The device samples every sample_period_us (GET_SAMPLERATE for the
// mode). A packet whose last sample is sample j reaches the host no earlier than the sample's
// time plus the packet's time on the wire (10 bits a byte at the baud rate), later when the USB
// adapter or the host delay it. So offset = received - wire - j * period bounds the sample
// clock's origin from above for every packet, and the smallest bound over the last window_us is
// the estimate: the least-delayed packet of the window fixes it. Sample j's time is then
// origin + j * period. After lost bytes the samples lost are counted from the angle the head
// turned (over the average angle per sample), when that turn is under half a revolution and the
// time since the last packet (received in an earlier read) does not leave room for a whole lost
// revolution (0.75 of one); otherwise the count is unknown and the clock starts afresh (a new
// epoch; rays before the gap keep the old epoch's origin). Bridging keeps the times right when the packets after a loss
// arrive late (a burst of garbage holds up the line behind it), and late reads by a busy host
// (a backlog read at once) cost nothing: the least-delayed packet still fixes the origin.
// Not detected: a device that falls silent for a whole number of turns and resumes with no byte
// lost and its angles following on (nothing in the stream shows it; a host read delay looks the
// same). Its rays are then numbered too low and timed early until the clock's window (1 s) has
// passed the silence. Times are given out when a revolution is complete, from the best origin
// known then; where two epochs' estimates would put a ray at or before the one before it, it is
// placed 1 us after it, so times always rise.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "botlab/common/time.hpp"
#include "botlab/drivers/rplidar/response_parser.hpp"

namespace botlab::rplidar {

struct ScanRay {
  double angle_rad = 0.0;  // clockwise seen from above, [0, 2 pi)
  float range_m = 0.0f;    // 0 = no return
  float intensity = 0.0f;  // the node's quality (see AssemblerOptions for express)
  TimestampUs utime = 0;   // host clock, when the sample was measured
};

struct Revolution {
  TimestampUs utime = 0;      // the first ray's time
  std::vector<ScanRay> rays;  // in measurement order (angles ascending)
  bool gaps = false;          // bytes were lost during it: some rays are missing
};

class SampleClock {
 public:
  SampleClock(double sample_period_us, TimestampUs window_us);
  void reset();
  // A packet whose last sample is number `last_sample` (counted from the reset) arrived at
  // received_us, its last byte after wire_us on the line.
  void observe(int64_t last_sample, TimestampUs received_us, double wire_us);
  // Sample `index`'s time; only meaningful after an observe().
  TimestampUs time_of(int64_t index) const;
  bool started() const { return !window_.empty(); }
  // The estimated time of sample 0 [us]; 0 before the first observe().
  double origin_us() const { return window_.empty() ? 0.0 : window_.front().second; }
  double period_us() const { return period_us_; }

 private:
  double period_us_;
  TimestampUs window_us_;
  std::deque<std::pair<TimestampUs, double>> window_;  // (received, offset) offsets increasing
};

struct AssemblerOptions {
  double sample_period_us = 500.0;          // > 0: from GET_SAMPLERATE for the scan mode
  int baud = 115200;                        // > 0: for the wire time of a packet
  TimestampUs clock_window_us = 1'000'000;  // > 0: the SampleClock's window
  int min_quality = 0;                      // 0..63: nodes of lower quality are reported as no return
  float express_quality = 47.0f;            // intensity of an express return (capsules carry no quality)
  void check() const;                       // throws std::invalid_argument naming the field
};

struct AssemblerStats {
  uint64_t revolutions = 0;
  uint64_t rays = 0;
  uint64_t partial_revolutions = 0;   // dropped: begun before the scan started or restarted
  uint64_t undecodable_capsules = 0;  // no directly following capsule to decode them with
  uint64_t low_quality_rays = 0;      // reported as no return because of min_quality
  uint64_t clock_restarts = 0;        // the sample clock started afresh after lost bytes
  uint64_t gaps_bridged = 0;          // lost bytes whose lost samples were counted from the angle
};

class ScanAssembler {
 public:
  explicit ScanAssembler(AssemblerOptions options);

  // A new scan session (after the scan request): drops whatever is in progress.
  void restart();
  void add_node(const NodePacket& packet, TimestampUs received_us, std::vector<Revolution>& done);
  void add_capsule(const CapsulePacket& packet, TimestampUs received_us, std::vector<Revolution>& done);

  const AssemblerStats& stats() const { return stats_; }
  const AssemblerOptions& options() const { return options_; }

 private:
  void add_sample(double angle_deg, float range_m, float intensity, int64_t sample, bool new_revolution,
                  std::vector<Revolution>& done);
  void note_gap();
  bool bridge_gap(double angle_deg, TimestampUs received_us, int64_t& next_sample);
  void note_progress(double angle_deg, int64_t sample, TimestampUs received_us, bool contiguous, int samples_between);
  void drop_current();
  void assign_times(Revolution& rev);

  AssemblerOptions options_;
  double wire_us_per_byte_;
  SampleClock clock_;
  int64_t next_sample_ = 0;          // sample count since the clock's reset
  bool in_revolution_ = false;       // `current_` began at a revolution start
  Revolution current_;               // its rays' utime hold sample numbers until assign_times()
  std::vector<int> current_epochs_;  // the clock epoch of each ray of current_
  int epoch_ = 0;
  std::map<int, double> frozen_origins_us_;  // of epochs ended by a gap
  struct LastPacket {
    bool valid = false;
    double angle_deg = 0.0;  // its first sample's
    int64_t sample = 0;
    TimestampUs received_us = 0;
  } last_;
  double step_deg_ = 0.0;  // average angle between consecutive samples
  bool have_prev_raw_angle_ = false;
  double prev_raw_angle_deg_ = 0.0;
  // Express: the capsule waiting for its successor, and the number of its first sample.
  std::optional<Capsule> pending_capsule_;
  int64_t pending_first_sample_ = 0;
  AssemblerStats stats_;
};

}  // namespace botlab::rplidar

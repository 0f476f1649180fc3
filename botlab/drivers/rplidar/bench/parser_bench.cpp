// Throughput of the RPLidar stream parser and revolution assembler on SCAN nodes, EXPRESS_SCAN
// capsules and streams with 1% garbage, in bytes per second (Google Benchmark's bytes_per_second).
// One RPLidar A2 at 256000 baud delivers at most 25.6 kB/s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "botlab/drivers/rplidar/response_parser.hpp"
#include "botlab/drivers/rplidar/scan_assembler.hpp"

namespace {
using namespace botlab::rplidar;

std::vector<uint8_t> node_stream(int count, double garbage_fraction) {
  std::vector<uint8_t> out;
  const auto d = encode_descriptor(*standard_descriptor(data_type::kMeasurement));
  out.insert(out.end(), d.begin(), d.end());
  std::mt19937 rng(1);
  for (int i = 0; i < count; ++i) {
    MeasurementNode n;
    n.start = i % 360 == 0;
    n.quality = 47;
    n.angle_q6 = static_cast<uint16_t>(std::lround(360.0 * (i % 360 + 0.5) / 360 * 64));
    n.distance_q2 = static_cast<uint16_t>(4000 + i % 8000);
    const auto b = encode_node(n);
    out.insert(out.end(), b.begin(), b.end());
    if (std::uniform_real_distribution<double>(0, 1)(rng) < garbage_fraction) {
      for (int g = 0; g < 20; ++g) out.push_back(static_cast<uint8_t>(rng()));
    }
  }
  return out;
}

std::vector<uint8_t> capsule_stream(int count) {
  std::vector<uint8_t> out;
  const auto d = encode_descriptor(*standard_descriptor(data_type::kCapsule));
  out.insert(out.end(), d.begin(), d.end());
  for (int c = 0; c < count; ++c) {
    Capsule cap;
    cap.start = c == 0;
    cap.start_angle_q6 = static_cast<uint16_t>(std::lround(std::fmod(32.0 * c * 0.9, 360.0) * 64) % kFullTurnQ6);
    for (auto& cab : cap.cabins) cab.distance_mm = {1500, 1501};
    const auto b = encode_capsule(cap);
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

void run(benchmark::State& state, const std::vector<uint8_t>& bytes, uint8_t type, double period_us) {
  std::vector<Response> out;
  std::vector<Revolution> revs;
  uint64_t revolutions = 0;
  for (auto _ : state) {
    ResponseParser parser;
    parser.expect(type);
    ScanAssembler assembler(AssemblerOptions{period_us});
    botlab::TimestampUs now = 0;
    for (size_t i = 0; i < bytes.size(); i += 512) {
      out.clear();
      revs.clear();
      parser.feed(bytes.data() + i, std::min<size_t>(512, bytes.size() - i), out);
      now += 1000;
      for (const auto& r : out) {
        if (const auto* n = std::get_if<NodePacket>(&r)) assembler.add_node(*n, now, revs);
        if (const auto* c = std::get_if<CapsulePacket>(&r)) assembler.add_capsule(*c, now, revs);
      }
      revolutions += revs.size();
    }
    benchmark::DoNotOptimize(revolutions);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes.size()));
}

void BM_StandardNodes(benchmark::State& state) {
  static const auto bytes = node_stream(200000, 0.0);
  run(state, bytes, data_type::kMeasurement, 500);
}
void BM_StandardNodesOnePercentGarbage(benchmark::State& state) {
  static const auto bytes = node_stream(200000, 0.01);
  run(state, bytes, data_type::kMeasurement, 500);
}
void BM_ExpressCapsules(benchmark::State& state) {
  static const auto bytes = capsule_stream(12000);
  run(state, bytes, data_type::kCapsule, 250);
}
BENCHMARK(BM_StandardNodes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StandardNodesOnePercentGarbage)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpressCapsules)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

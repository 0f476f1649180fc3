// libFuzzer entry point for the RPLidar response parser and assembler (built only with Clang;
// see CMakeLists.txt). The first byte picks the expected answer type, the rest is the stream,
// fed in chunks whose sizes come from the data too.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "botlab/drivers/rplidar/response_parser.hpp"
#include "botlab/drivers/rplidar/scan_assembler.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace botlab::rplidar;
  if (size < 2) return 0;
  static const uint8_t kTypes[] = {data_type::kMeasurement, data_type::kCapsule,    data_type::kHealth,
                                   data_type::kDeviceInfo,  data_type::kSampleRate, data_type::kAccBoardFlag};
  ResponseParser parser;
  parser.expect(kTypes[data[0] % 6]);
  ScanAssembler assembler(AssemblerOptions{});
  std::vector<Response> out;
  std::vector<Revolution> revs;
  size_t i = 1;
  botlab::TimestampUs now = 0;
  while (i < size) {
    const size_t n = std::min(size - i, static_cast<size_t>(1 + data[i] % 97));
    out.clear();
    parser.feed(data + i, n, out);
    i += n;
    now += 1000;
    for (const auto& r : out) {
      if (const auto* node = std::get_if<NodePacket>(&r)) assembler.add_node(*node, now, revs);
      if (const auto* cap = std::get_if<CapsulePacket>(&r)) assembler.add_capsule(*cap, now, revs);
    }
  }
  const auto& s = parser.stats();
  if (s.bytes != s.packet_bytes + s.skipped_bytes + s.unsolicited_bytes + s.abandoned_bytes + parser.buffered()) {
    std::abort();
  }
  return 0;
}

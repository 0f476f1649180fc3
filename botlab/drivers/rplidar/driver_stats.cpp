#include "botlab/drivers/rplidar/driver_stats.hpp"

#include <algorithm>
#include <cstdio>

namespace botlab::rplidar {

void LatencyStats::add(double us) {
  ++count;
  sum_us += us;
  max_us = std::max(max_us, us);
}

std::string format_driver_stats(const DriverStats& now, const DriverStats& before, const LatencyStats& latency,
                                double interval_s, DriverState state) {
  const auto rate = [interval_s](uint64_t a, uint64_t b) {
    return interval_s > 0 ? static_cast<double>(a - b) / interval_s : 0.0;
  };
  const auto& p = now.parser;
  const auto& a = now.assembler;
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "%s | rx %.0f B/s, tx %.0f B/s | %.1f rev/s, %.0f rays/s | latency mean %.2f ms, max %.2f ms"
      " | totals: rx %llu B, revolutions %llu, skipped %llu B, unsolicited %llu B, node failures %llu,"
      " capsule sync %llu, capsule cksum %llu, continuity %llu, resyncs %llu, partial revs %llu,"
      " undecodable capsules %llu, stalls %llu, health warnings %llu, health errors %llu,"
      " resets %llu, unanswered %llu, reconnects %llu, failed opens %llu",
      driver_state_name(state).c_str(), rate(now.rx_bytes, before.rx_bytes), rate(now.tx_bytes, before.tx_bytes),
      rate(now.revolutions, before.revolutions), rate(a.rays, before.assembler.rays), latency.mean_us() / 1000.0,
      latency.max_us / 1000.0, static_cast<unsigned long long>(now.rx_bytes),
      static_cast<unsigned long long>(now.revolutions), static_cast<unsigned long long>(p.skipped_bytes),
      static_cast<unsigned long long>(p.unsolicited_bytes), static_cast<unsigned long long>(p.node_check_failures),
      static_cast<unsigned long long>(p.capsule_sync_failures),
      static_cast<unsigned long long>(p.capsule_checksum_failures),
      static_cast<unsigned long long>(p.node_continuity_failures + p.capsule_continuity_failures),
      static_cast<unsigned long long>(p.resyncs), static_cast<unsigned long long>(a.partial_revolutions),
      static_cast<unsigned long long>(a.undecodable_capsules), static_cast<unsigned long long>(now.stalls),
      static_cast<unsigned long long>(now.health_warnings), static_cast<unsigned long long>(now.health_errors),
      static_cast<unsigned long long>(now.resets), static_cast<unsigned long long>(now.unanswered_requests),
      static_cast<unsigned long long>(now.reconnects()), static_cast<unsigned long long>(now.open_failures));
  return buf;
}

}  // namespace botlab::rplidar

#pragma once
// Delivering what a program published before it exits. LCM's udpm:// sends each message inside
// publish() and memq:// never leaves the process, but the tcpq:// provider writes into a TCP
// socket (several small send()s per message, no TCP_NODELAY), so a burst can still sit in the
// kernel's send queue when the program returns. Closing a socket while the hub's messages wait
// unread in its receive buffer makes the kernel reset the connection (RFC 2525 2.17; Linux does)
// and discard the queued data: the hub never sees the last messages. finish_lcm_delivery() half-
// closes the connection (shutdown(SHUT_WR): every queued byte is sent, then end of file) and
// reads and discards what the hub still sends until the hub closes its side, so the close that
// follows is an orderly one. Call it after the last publish and after every subscription has
// ended (on tcpq an ending subscription sends UNSUBSCRIBE, which a half-closed connection cannot
// carry), before the lcm::LCM is destroyed; after it the LCM can no longer publish.
// Seen in the full-stack PIL test (strace of the drive host): the last MBOT_MOTOR_COMMAND and the
// UNSUBSCRIBE LCM sends at exit left the host 4 ms before close(); the hub got the first 4 bytes
// of the UNSUBSCRIBE, then a reset, and 131 of 132 commands.
#include <chrono>
#include <cstdint>
#include <string>

namespace lcm {
class LCM;
}

namespace botlab {

struct LcmDelivery {
  bool stream = false;           // the LCM's descriptor is a stream socket (tcpq://); else nothing to do
  bool delivered = false;        // stream: the hub closed its side after our end of file
  uint64_t discarded_bytes = 0;  // what the hub sent after our last read (unread messages)
  std::string problem;           // stream and not delivered: why (a socket error, the timeout)
};

// Waits at most `timeout` for the hub to close its side.
LcmDelivery finish_lcm_delivery(lcm::LCM& lcm, std::chrono::milliseconds timeout = std::chrono::milliseconds(2000));

}  // namespace botlab

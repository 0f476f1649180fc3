/* The text console (USB CDC function 0, /dev/mbot_tty on the Raspberry Pi): what the firmware
 * tells a person, as CRLF-terminated lines. At boot: the banner, firmware and protocol versions,
 * the calibration in use and why, the IMU and FRAM state. Afterwards, checked once per
 * MBOT_CONSOLE_PERIOD_US: one line per kind of fault that happened since the last check
 * (command timeouts, IMU read errors, frame errors, frames dropped on the host link), a note when
 * flow control paused the host's input (nothing lost), and a line when the calibration in use
 * changes. No printf: the formatting is this file's own (newlib's
 * would pull in double-precision code). */
#ifndef MBOT_APP_CONSOLE_H
#define MBOT_APP_CONSOLE_H

#include <stddef.h>
#include <stdint.h>

#include "mbot_app/firmware.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MBOT_CONSOLE_PERIOD_US 1000000u
#define MBOT_CONSOLE_LINE_BYTES 96u

/* Link counters the board layer adds (frames it could not send, bytes it could not receive). */
typedef struct mbot_console_link {
  uint32_t tx_dropped_no_host; /* host link closed (USB: no DTR) */
  uint32_t tx_dropped_full;    /* queue full */
  uint32_t rx_lost;
  uint32_t rx_paused; /* host input paused by flow control (USB NAKs; nothing lost) */
} mbot_console_link_t;

typedef struct mbot_console {
  uint64_t next_check_us;
  uint32_t timeouts;
  uint32_t imu_errors;
  uint32_t rx_errors;
  uint32_t tx_dropped_full;
  uint32_t rx_lost;
  uint32_t rx_paused;
  bool calib_valid;
  mbot_calib_status_t calib_status;
} mbot_console_t;

/* The boot text for fw (booted) into out (NUL-terminated); returns its length (0 if cap is too
 * small for all of it). Starts the change tracking. */
size_t mbot_console_boot(mbot_console_t *c, const mbot_firmware_t *fw, uint64_t now_us, char *out, size_t cap);

/* Lines for what changed since the last check (nothing before the next check time). */
size_t mbot_console_update(mbot_console_t *c, const mbot_firmware_t *fw, const mbot_console_link_t *link,
                           uint64_t now_us, char *out, size_t cap);

#ifdef __cplusplus
}
#endif

#endif

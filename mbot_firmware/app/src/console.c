#include "mbot_app/console.h"

#include "mbot_app/bhi160b.h"
#include "mbot_app/version.h"
#include "mbot_protocol/messages.h"

typedef struct text {
  char *buf;
  size_t cap;
  size_t len;
  bool overflow;
} text_t;

static void put(text_t *t, const char *s) {
  while (*s != '\0') {
    if (t->len + 1u >= t->cap) {
      t->overflow = true;
      return;
    }
    t->buf[t->len++] = *s++;
  }
  t->buf[t->len] = '\0';
}

static void put_u32(text_t *t, uint32_t v) {
  char digits[11];
  size_t n = 0u;
  do {
    digits[n++] = (char)('0' + v % 10u);
    v /= 10u;
  } while (v != 0u);
  char s[12];
  for (size_t i = 0; i < n; ++i) s[i] = digits[n - 1u - i];
  s[n] = '\0';
  put(t, s);
}

static void put_version(text_t *t) {
  put_u32(t, MBOT_FW_VERSION_MAJOR);
  put(t, ".");
  put_u32(t, MBOT_FW_VERSION_MINOR);
  put(t, ".");
  put_u32(t, MBOT_FW_VERSION_PATCH);
}

static uint32_t rx_errors(const mbot_firmware_t *fw) {
  const mbot_parser_stats_t *s = &fw->parser.stats;
  return s->bad_length_checksum + s->oversize + s->bad_payload_checksum + s->unknown_topic + fw->decode_failures;
}

static void put_calibration(text_t *t, const mbot_firmware_t *fw) {
  put(t, "calibration: ");
  if (fw->calib_valid) {
    put(t, fw->calib_status == MBOT_CALIB_OK ? "stored, in use" : "in use, not stored (");
    if (fw->calib_status != MBOT_CALIB_OK) {
      put(t, mbot_calib_status_str(fw->calib_status));
      put(t, ")");
    }
  } else {
    put(t, "not valid (");
    put(t, mbot_calib_status_str(fw->calib_status));
    put(t, "): feedback-only wheel control");
  }
  put(t, "\r\n");
}

static void remember(mbot_console_t *c, const mbot_firmware_t *fw, const mbot_console_link_t *link) {
  c->timeouts = fw->drive.timeouts;
  c->imu_errors = fw->imu_errors;
  c->rx_errors = rx_errors(fw);
  c->calib_valid = fw->calib_valid;
  c->calib_status = fw->calib_status;
  if (link != NULL) {
    c->tx_dropped_full = link->tx_dropped_full;
    c->rx_lost = link->rx_lost;
    c->rx_paused = link->rx_paused;
  }
}

/* The IMU line of the boot text: which one is in use, or why none is. */
static void put_imu(text_t *t, const mbot_fw_boot_info_t *info) {
  if (info->imu_present) {
    put(t, info->imu_kind == MBOT_IMU_KIND_BHI160B    ? "imu: present (BHI160B, patch loaded)\r\n"
           : info->imu_kind == MBOT_IMU_KIND_ICM20948 ? "imu: present (ICM-20948)\r\n"
                                                      : "imu: present\r\n");
  } else if (info->imu_kind == MBOT_IMU_KIND_BHI160B) {
    put(t, "fault: imu not loaded: BHI160B, ");
    put(t, mbot_bhi160b_result_str((mbot_bhi160b_result_t)info->imu_load));
    put(t, ": odometry runs without the gyro\r\n");
  } else {
    put(t, "fault: imu missing: odometry runs without the gyro\r\n");
  }
}

size_t mbot_console_boot(mbot_console_t *c, const mbot_firmware_t *fw, uint64_t now_us, char *out, size_t cap) {
  text_t t = {out, cap, 0u, false};
  if (cap > 0u) out[0] = '\0';
  put(&t, "\r\n" MBOT_FW_BANNER_TEXT "\r\nfirmware ");
  put_version(&t);
  put(&t, ", protocol ");
  put_u32(&t, MBOT_PROTOCOL_VERSION);
  put(&t, "; serial protocol on USB interface 2 and UART0, this console on interface 0\r\n");
  put_calibration(&t, fw);
  put_imu(&t, &fw->info);
  if (fw->calib_status == MBOT_CALIB_NO_DEVICE) {
    put(&t, "fault: fram missing: calibration cannot be loaded or stored\r\n");
  }
  const mbot_console_link_t none = {0u, 0u, 0u, 0u};
  remember(c, fw, &none);
  c->next_check_us = now_us + MBOT_CONSOLE_PERIOD_US;
  if (t.overflow) {
    if (cap > 0u) out[0] = '\0';
    return 0u;
  }
  return t.len;
}

/* "<kind>: <what> +<delta> (total <n>)" when a counter grew. */
static void put_growth_as(text_t *t, const char *kind, const char *what, uint32_t before, uint32_t now) {
  if (now == before) return;
  put(t, kind);
  put(t, ": ");
  put(t, what);
  put(t, " +");
  put_u32(t, now - before);
  put(t, " (total ");
  put_u32(t, now);
  put(t, ")\r\n");
}

static void put_growth(text_t *t, const char *what, uint32_t before, uint32_t now) {
  put_growth_as(t, "fault", what, before, now);
}

size_t mbot_console_update(mbot_console_t *c, const mbot_firmware_t *fw, const mbot_console_link_t *link,
                           uint64_t now_us, char *out, size_t cap) {
  if (cap > 0u) out[0] = '\0';
  if (now_us < c->next_check_us) return 0u;
  while (c->next_check_us <= now_us) c->next_check_us += MBOT_CONSOLE_PERIOD_US;
  text_t t = {out, cap, 0u, false};
  put_growth(&t, "command timeouts (motors stopped)", c->timeouts, fw->drive.timeouts);
  put_growth(&t, "imu read errors", c->imu_errors, fw->imu_errors);
  put_growth(&t, "frame errors from the host", c->rx_errors, rx_errors(fw));
  put_growth(&t, "frames dropped, host link full", c->tx_dropped_full, link->tx_dropped_full);
  put_growth(&t, "bytes lost from the host", c->rx_lost, link->rx_lost);
  put_growth_as(&t, "note", "host input paused by flow control, nothing lost", c->rx_paused, link->rx_paused);
  if (fw->calib_valid != c->calib_valid || fw->calib_status != c->calib_status) {
    put_calibration(&t, fw);
  }
  remember(c, fw, link);
  return t.overflow ? 0u : t.len;
}

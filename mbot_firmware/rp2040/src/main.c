/* MBot RP2040 firmware entry: hardware bring-up, then the event loop.
 *
 * Start-up order: clocks; motors first among the peripherals, so they are held at duty 0 before
 * anything else can fail; LED, timer, cycle counter, UART, USB (attaches to the host), encoders,
 * I2C, IMU probe (and, for a BHI160B, its patch upload: about 0.6 s for Bosch's 21 KB at
 * 375 kHz); then the portable firmware boots (calibration load, banner frames) and the
 * console gets its boot text. Host links: frames go out on UART0 and, while a host holds DTR,
 * on the USB data function; frames are accepted from either (one host at a time: the two byte
 * streams share one parser). The control loop is paced by timer alarm
 * 0 every BOARD_LOOP_PERIOD_US (100 Hz) on absolute deadlines (mbot_app/loop_timing.h). Between
 * events the core sleeps in WFI: interrupts are masked while checking for work so that an
 * interrupt arriving just before WFI still wakes it (WFI wakes on a pending interrupt even
 * with PRIMASK set; ARMv6-M B1.5.17). */
#include <stdint.h>

#include "board_config.h"
#include "clocks.h"
#include "cycles.h"
#include "encoders.h"
#include "i2c.h"
#include "imus.h"
#include "led.h"
#include "mbot_app/console.h"
#include "mbot_app/firmware.h"
#include "mbot_app/loop_timing.h"
#include "motors.h"
#include "nvic.h"
#include "regs.h"
#include "resets.h"
#include "timer.h"
#include "uart.h"
#include "usb.h"

static mbot_firmware_t g_fw;
static mbot_console_t g_console;

/* Host input in 16-byte chunks, until the rings are empty or a loop tick is due: the control
 * loop goes first and waits at most for one chunk (USB delivers a burst far faster than UART0;
 * what is left waits in the rings, and a full USB ring NAKs the host). */
static void receive_pending(void) {
  uint8_t buf[16];
  size_t n;
  while (!timer_tick_pending() && (n = uart_read(buf, sizeof buf)) > 0u) {
    mbot_fw_receive(&g_fw, buf, n, timer_now_us());
  }
  while (!timer_tick_pending() && (n = usb_data_read(buf, sizeof buf)) > 0u) {
    mbot_fw_receive(&g_fw, buf, n, timer_now_us());
  }
}

/* Before each loop iteration: a host that opened the data function (raised DTR) since the last
 * one gets the boot frames it missed, ahead of any telemetry. */
static void announce_if_opened(uint64_t now_us) {
  static uint32_t opens_seen;
  const uint32_t opens = usb_stats().data_opens;
  if (opens != opens_seen) mbot_fw_announce(&g_fw, now_us);
  opens_seen = opens;
}

/* After each loop iteration: the console's lines for what changed. */
static void console_report(uint64_t now_us) {
  const usb_stats_t u = usb_stats();
  const mbot_console_link_t link = {u.data_tx_no_host, u.data_tx_full + uart_tx_dropped(),
                                    u.data_rx_lost + uart_rx_lost(), u.data_rx_throttled};
  char text[4u * MBOT_CONSOLE_LINE_BYTES];
  const size_t n = mbot_console_update(&g_console, &g_fw, &link, now_us, text, sizeof text);
  if (n > 0u) (void)usb_console_write(text, n);
}

static void run_loop_iteration(mbot_loop_schedule_t *schedule) {
  const uint64_t now_us = timer_now_us();
  timer_arm_tick(mbot_loop_schedule_advance(schedule, now_us));
  announce_if_opened(now_us);
  const uint32_t start = cycles_now();
  mbot_fw_loop(&g_fw, now_us);
  const uint32_t end = cycles_now();
  mbot_fw_note_loop_cycles(&g_fw, mbot_down_counter24_elapsed(start, end));
  led_set(mbot_led_is_on(mbot_fw_led_code(&g_fw), now_us));
  console_report(now_us);
}

int main(void) {
  clocks_init();
  resets_cycle(RESET_IO_BANK0 | RESET_PADS_BANK0);
  motors_init();
  led_init();
  timer_init();
  cycles_init();
  uart_init(BOARD_UART_BAUD);
  usb_init();
  encoders_init();
  i2c_init();
  uint8_t imu_kind = 0u;
  uint8_t imu_load = 0u;
  const bool imu_present = imus_init(&imu_kind, &imu_load);

  const mbot_fw_boot_info_t info = {BOARD_LOOP_PERIOD_US, BOARD_CLK_SYS_HZ, imu_present, imu_kind, imu_load};
  if (!mbot_fw_boot(&g_fw, &info, timer_now_us())) led_fault_blink();
  char boot_text[8u * MBOT_CONSOLE_LINE_BYTES];
  const size_t boot_len = mbot_console_boot(&g_console, &g_fw, timer_now_us(), boot_text, sizeof boot_text);
  (void)usb_console_write(boot_text, boot_len);

  mbot_loop_schedule_t schedule;
  (void)mbot_loop_schedule_start(&schedule, BOARD_LOOP_PERIOD_US, timer_now_us());
  timer_arm_tick(schedule.next_deadline_us);

  for (;;) {
    receive_pending();
    if (timer_take_ticks() > 0u) run_loop_iteration(&schedule);
    const uint32_t primask = irq_save();
    if (!uart_rx_pending() && !usb_data_rx_pending() && !timer_tick_pending()) cpu_wfi();
    irq_restore(primask);
  }
}

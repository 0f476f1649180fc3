/* What the board LED (GPIO25) shows, as a pure function of the firmware's condition and time.
 *
 * Every pattern repeats every 2 s. A pattern of N blinks is N pulses of 150 ms on / 150 ms off
 * starting at the top of the period, then dark for the rest of it:
 *
 *   condition (most severe first)       pattern
 *   fault (HardFault, never returns)    10 Hz continuous flashing (led_fault_blink in the board)
 *   IMU missing (none found)            3 blinks
 *   IMU not loaded (a BHI160B whose     6 blinks
 *     patch is missing or was refused)
 *   FRAM missing                        4 blinks
 *   calibration invalid                 2 blinks
 *   calibration mode running            5 Hz flashing (100 ms on / 100 ms off)
 *   normal (heartbeat)                  1 blink
 *
 * Only the most severe condition present is shown. */
#ifndef MBOT_APP_LED_PATTERN_H
#define MBOT_APP_LED_PATTERN_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mbot_led_code {
  MBOT_LED_HEARTBEAT = 0,
  MBOT_LED_CALIBRATING = 1,
  MBOT_LED_CALIB_INVALID = 2,
  MBOT_LED_FRAM_MISSING = 3,
  MBOT_LED_IMU_MISSING = 4,
  MBOT_LED_IMU_NOT_LOADED = 5
} mbot_led_code_t;

#define MBOT_LED_PERIOD_US 2000000u
#define MBOT_LED_PULSE_US 150000u
#define MBOT_LED_CALIBRATING_HALF_US 100000u
#define MBOT_LED_FAULT_HALF_US 50000u

/* The code to show for the given conditions (most severe wins, table above). */
mbot_led_code_t mbot_led_select(bool imu_missing, bool imu_not_loaded, bool fram_missing, bool calib_invalid,
                                bool calibrating);

/* Number of blinks per period for a blink code (0 for the flashing calibration pattern). */
uint32_t mbot_led_blinks(mbot_led_code_t code);

/* LED state (true = on) for code at time now_us on a monotonic clock. */
bool mbot_led_is_on(mbot_led_code_t code, uint64_t now_us);

#ifdef __cplusplus
}
#endif

#endif

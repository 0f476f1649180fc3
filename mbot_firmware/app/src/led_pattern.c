#include "mbot_app/led_pattern.h"

mbot_led_code_t mbot_led_select(bool imu_missing, bool imu_not_loaded, bool fram_missing, bool calib_invalid,
                                bool calibrating) {
  if (imu_missing) return MBOT_LED_IMU_MISSING;
  if (imu_not_loaded) return MBOT_LED_IMU_NOT_LOADED;
  if (fram_missing) return MBOT_LED_FRAM_MISSING;
  if (calib_invalid) return MBOT_LED_CALIB_INVALID;
  if (calibrating) return MBOT_LED_CALIBRATING;
  return MBOT_LED_HEARTBEAT;
}

uint32_t mbot_led_blinks(mbot_led_code_t code) {
  switch (code) {
    case MBOT_LED_HEARTBEAT: return 1u;
    case MBOT_LED_CALIB_INVALID: return 2u;
    case MBOT_LED_IMU_MISSING: return 3u;
    case MBOT_LED_FRAM_MISSING: return 4u;
    case MBOT_LED_IMU_NOT_LOADED: return 6u;
    case MBOT_LED_CALIBRATING: return 0u;
  }
  return 1u;
}

bool mbot_led_is_on(mbot_led_code_t code, uint64_t now_us) {
  if (code == MBOT_LED_CALIBRATING) {
    return (now_us / MBOT_LED_CALIBRATING_HALF_US) % 2u == 0u;
  }
  const uint64_t phase_us = now_us % MBOT_LED_PERIOD_US;
  const uint64_t pulse = phase_us / MBOT_LED_PULSE_US; /* on, off, on, off, ... */
  return pulse < 2u * mbot_led_blinks(code) && pulse % 2u == 0u;
}

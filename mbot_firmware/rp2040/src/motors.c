/* PWM (datasheet 4.5): slice 1 free-running, DIV = 1, TOP = 12499, so the counter wraps every
 * 12500 clk_sys cycles = 10 kHz at 125 MHz; channel output is high while counter < CC, so
 * CC = round(|duty| * 12500) gives the duty (CC = TOP + 1 is 100%). GPIO n drives slice
 * (n >> 1) & 7, channel n & 1 (4.5.2): GPIO2 = 1A, GPIO3 = 1B. */
#include "motors.h"

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "board_config.h"
#include "gpio.h"
#include "regs.h"
#include "resets.h"

#define PWM_SLICE 1u
#define PWM_WRAP_COUNTS (BOARD_CLK_SYS_HZ / BOARD_PWM_HZ) /* 12500 */

_Static_assert(((BOARD_LEFT_PWM_PIN >> 1) & 7u) == PWM_SLICE && (BOARD_LEFT_PWM_PIN & 1u) == 0u,
               "left motor must be PWM slice 1 channel A");
_Static_assert(((BOARD_RIGHT_PWM_PIN >> 1) & 7u) == PWM_SLICE && (BOARD_RIGHT_PWM_PIN & 1u) == 1u,
               "right motor must be PWM slice 1 channel B");
_Static_assert(PWM_WRAP_COUNTS* BOARD_PWM_HZ == BOARD_CLK_SYS_HZ && PWM_WRAP_COUNTS <= 65536u,
               "PWM frequency must divide clk_sys into a 16-bit period");

static uint32_t duty_to_level(float magnitude) {
  if (!(magnitude > 0.0f)) return 0u; /* also NaN */
  if (magnitude >= 1.0f) return PWM_WRAP_COUNTS;
  return (uint32_t)lroundf(magnitude * (float)PWM_WRAP_COUNTS);
}

static void set_levels(uint32_t left_level, uint32_t right_level) {
  REG32(PWM_CH_CC(PWM_SLICE)) = (left_level << PWM_CC_A_LSB) | (right_level << PWM_CC_B_LSB);
}

void motors_init(void) {
  resets_cycle(RESET_PWM);
  REG32(PWM_CH_CSR(PWM_SLICE)) = 0u;
  REG32(PWM_CH_DIV(PWM_SLICE)) = 1u << PWM_DIV_INT_LSB;
  REG32(PWM_CH_TOP(PWM_SLICE)) = PWM_WRAP_COUNTS - 1u;
  REG32(PWM_CH_CTR(PWM_SLICE)) = 0u;
  set_levels(0u, 0u);
  REG32(PWM_CH_CSR(PWM_SLICE)) = PWM_CSR_EN;
  gpio_init_output(BOARD_LEFT_DIR_PIN, false);
  gpio_init_output(BOARD_RIGHT_DIR_PIN, false);
  gpio_set_function(BOARD_LEFT_PWM_PIN, GPIO_FUNC_PWM, GPIO_PULL_NONE);
  gpio_set_function(BOARD_RIGHT_PWM_PIN, GPIO_FUNC_PWM, GPIO_PULL_NONE);
}

void motors_set_duty(float left, float right) {
  const float l = (float)BOARD_LEFT_MOTOR_POLARITY * (isfinite(left) ? left : 0.0f);
  const float r = (float)BOARD_RIGHT_MOTOR_POLARITY * (isfinite(right) ? right : 0.0f);
  gpio_put(BOARD_LEFT_DIR_PIN, l > 0.0f);
  gpio_put(BOARD_RIGHT_DIR_PIN, r > 0.0f);
  set_levels(duty_to_level(fabsf(l)), duty_to_level(fabsf(r)));
}

void motors_stop_now(void) { set_levels(0u, 0u); }

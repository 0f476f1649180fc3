#include "encoders.h"

#include "board_config.h"
#include "gpio.h"
#include "mbot_app/quadrature.h"
#include "nvic.h"
#include "regs.h"

static mbot_quadrature_t g_left;
static mbot_quadrature_t g_right;

#define LEFT_PINS ((1u << BOARD_LEFT_ENC_A_PIN) | (1u << BOARD_LEFT_ENC_B_PIN))
#define RIGHT_PINS ((1u << BOARD_RIGHT_ENC_A_PIN) | (1u << BOARD_RIGHT_ENC_B_PIN))

static uint32_t level(uint32_t levels, uint32_t pin) { return (levels >> pin) & 1u; }

void encoders_init(void) {
  gpio_init_input(BOARD_LEFT_ENC_A_PIN, GPIO_PULL_UP);
  gpio_init_input(BOARD_LEFT_ENC_B_PIN, GPIO_PULL_UP);
  gpio_init_input(BOARD_RIGHT_ENC_A_PIN, GPIO_PULL_UP);
  gpio_init_input(BOARD_RIGHT_ENC_B_PIN, GPIO_PULL_UP);
  const uint32_t levels = gpio_read_all();
  mbot_quadrature_init(&g_left, level(levels, BOARD_LEFT_ENC_A_PIN), level(levels, BOARD_LEFT_ENC_B_PIN));
  mbot_quadrature_init(&g_right, level(levels, BOARD_RIGHT_ENC_A_PIN), level(levels, BOARD_RIGHT_ENC_B_PIN));
  gpio_enable_edge_irq(BOARD_LEFT_ENC_A_PIN);
  gpio_enable_edge_irq(BOARD_LEFT_ENC_B_PIN);
  gpio_enable_edge_irq(BOARD_RIGHT_ENC_A_PIN);
  gpio_enable_edge_irq(BOARD_RIGHT_ENC_B_PIN);
  nvic_enable(IRQ_IO_BANK0, 0u); /* highest priority: an edge must not wait */
}

void encoders_read(int32_t *left_ticks, int32_t *right_ticks) {
  *left_ticks = *(volatile int32_t *)&g_left.count;
  *right_ticks = *(volatile int32_t *)&g_right.count;
}

uint32_t encoders_errors(void) {
  const uint32_t primask = irq_save();
  const uint32_t errors = g_left.errors + g_right.errors;
  irq_restore(primask);
  return errors;
}

/* Clears the edge events first, then samples the levels: an edge arriving after the sample
 * raises the interrupt again, so no level change is lost between clear and read. */
void isr_io_bank0(void);
void isr_io_bank0(void) {
  const uint32_t pins = gpio_take_edge_events();
  const uint32_t levels = gpio_read_all();
  if (pins & LEFT_PINS) {
    mbot_quadrature_update(&g_left, level(levels, BOARD_LEFT_ENC_A_PIN), level(levels, BOARD_LEFT_ENC_B_PIN));
  }
  if (pins & RIGHT_PINS) {
    mbot_quadrature_update(&g_right, level(levels, BOARD_RIGHT_ENC_A_PIN), level(levels, BOARD_RIGHT_ENC_B_PIN));
  }
}

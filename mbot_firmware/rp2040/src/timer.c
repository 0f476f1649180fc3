#include "timer.h"

#include "nvic.h"
#include "regs.h"
#include "resets.h"

static volatile uint32_t g_pending_ticks;

void timer_init(void) {
  resets_cycle(RESET_TIMER);
  g_pending_ticks = 0u;
  REG32(TIMER_INTE) = TIMER_ALARM0_BIT;
  nvic_enable(IRQ_TIMER_0, 1u);
}

/* 4.6.4: read TIMERAWH, TIMERAWL, TIMERAWH again; if the high word moved, the low word wrapped
 * in between and is read again. Safe from any context (the latched TIMEHR/TIMELR pair is not). */
uint64_t timer_now_us(void) {
  uint32_t hi = REG32(TIMER_TIMERAWH);
  for (;;) {
    const uint32_t lo = REG32(TIMER_TIMERAWL);
    const uint32_t hi2 = REG32(TIMER_TIMERAWH);
    if (hi == hi2) return ((uint64_t)hi << 32) | lo;
    hi = hi2;
  }
}

void timer_delay_us(uint32_t us) {
  const uint64_t end = timer_now_us() + us;
  while (timer_now_us() < end) {}
}

/* An alarm fires when the low 32 bits of the time equal its value (4.6.3), so it is armed with
 * the deadline's low word and a deadline already passed would wait for the 32-bit wrap;
 * deadlines are at most one loop period ahead, far below the 71-minute wrap. */
void timer_arm_tick(uint64_t deadline_us) {
  REG32(TIMER_ALARM0) = (uint32_t)deadline_us;
  if (timer_now_us() > deadline_us && (REG32(TIMER_ARMED) & TIMER_ALARM0_BIT) != 0u) {
    REG32(TIMER_ARMED) = TIMER_ALARM0_BIT; /* disarm (write 1 to clear) and tick by hand */
    const uint32_t primask = irq_save();
    g_pending_ticks += 1u;
    irq_restore(primask);
  }
}

bool timer_tick_pending(void) { return g_pending_ticks != 0u; }

uint32_t timer_take_ticks(void) {
  const uint32_t primask = irq_save();
  const uint32_t ticks = g_pending_ticks;
  g_pending_ticks = 0u;
  irq_restore(primask);
  return ticks;
}

void isr_timer_0(void);
void isr_timer_0(void) {
  REG32(TIMER_INTR) = TIMER_ALARM0_BIT; /* write 1 to clear */
  g_pending_ticks += 1u;
}

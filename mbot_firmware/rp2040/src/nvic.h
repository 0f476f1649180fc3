/* Cortex-M0+ NVIC (ARMv6-M; datasheet 2.4.5) and PRIMASK. */
#ifndef MBOT_RP2040_NVIC_H
#define MBOT_RP2040_NVIC_H

#include <stdint.h>

/* Clears any pending state of irq, sets its priority (0 highest .. 3 lowest: the M0+ implements
 * the top 2 bits) and enables it. */
void nvic_enable(uint32_t irq, uint32_t priority);

/* Masks interrupts and returns the previous PRIMASK, for irq_restore. */
static inline uint32_t irq_save(void) {
  uint32_t primask;
  __asm__ volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
  return primask;
}

static inline void irq_restore(uint32_t primask) { __asm__ volatile("msr primask, %0" ::"r"(primask) : "memory"); }

static inline void cpu_wfi(void) { __asm__ volatile("wfi" ::: "memory"); }

#endif

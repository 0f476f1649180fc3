/* Vector table and reset handler (ARMv6-M: 16 system exceptions, then the RP2040's 32 IRQs,
 * datasheet 2.3.2). boot2 points VTOR here (0x10000100) and loads MSP from entry 0. The reset
 * handler copies .data from flash, zeroes .bss and calls main; faults stop the motors and flash
 * the LED fault pattern. */
#include <stdint.h>

#include "led.h"

extern uint32_t __stack_top;
extern uint32_t __data_start;
extern uint32_t __data_end;
extern uint32_t __data_load;
extern uint32_t __bss_start;
extern uint32_t __bss_end;

int main(void);
void reset_handler(void) __attribute__((noreturn));
void fault_handler(void) __attribute__((noreturn));
void isr_timer_0(void);
void isr_io_bank0(void);
void isr_uart0(void);
void isr_usbctrl(void);

void reset_handler(void) {
  uint32_t *dst = &__data_start;
  const uint32_t *src = &__data_load;
  while (dst < &__data_end) *dst++ = *src++;
  for (dst = &__bss_start; dst < &__bss_end; ++dst) *dst = 0u;
  (void)main();
  fault_handler();
}

/* HardFault, NMI, and any interrupt that is enabled without a handler: none should happen. */
void fault_handler(void) { led_fault_blink(); }

typedef void (*vector_t)(void);

#define IRQ_COUNT 32u

__attribute__((section(".vectors"), used)) static const vector_t g_vectors[16u + IRQ_COUNT] = {
    [0] = (vector_t)(uintptr_t)&__stack_top,
    [1] = reset_handler,
    [2] = fault_handler,    /* NMI */
    [3] = fault_handler,    /* HardFault */
    [11] = fault_handler,   /* SVCall */
    [14] = fault_handler,   /* PendSV */
    [15] = fault_handler,   /* SysTick (its interrupt is never enabled) */
    [16 + 0] = isr_timer_0, /* TIMER_IRQ_0 */
    [16 + 1] = fault_handler,
    [16 + 2] = fault_handler,
    [16 + 3] = fault_handler,
    [16 + 4] = fault_handler,
    [16 + 5] = isr_usbctrl, /* USBCTRL_IRQ */
    [16 + 6] = fault_handler,
    [16 + 7] = fault_handler,
    [16 + 8] = fault_handler,
    [16 + 9] = fault_handler,
    [16 + 10] = fault_handler,
    [16 + 11] = fault_handler,
    [16 + 12] = fault_handler,
    [16 + 13] = isr_io_bank0, /* IO_IRQ_BANK0 */
    [16 + 14] = fault_handler,
    [16 + 15] = fault_handler,
    [16 + 16] = fault_handler,
    [16 + 17] = fault_handler,
    [16 + 18] = fault_handler,
    [16 + 19] = fault_handler,
    [16 + 20] = isr_uart0, /* UART0_IRQ */
    [16 + 21] = fault_handler,
    [16 + 22] = fault_handler,
    [16 + 23] = fault_handler,
    [16 + 24] = fault_handler,
    [16 + 25] = fault_handler,
    [16 + 26] = fault_handler,
    [16 + 27] = fault_handler,
    [16 + 28] = fault_handler,
    [16 + 29] = fault_handler,
    [16 + 30] = fault_handler,
    [16 + 31] = fault_handler,
};

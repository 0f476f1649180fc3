/* Clock bring-up, following the datasheet's own order (2.15.6.1 "Configuring clk_sys", 2.16
 * "Crystal Oscillator", 2.18.2 "Calculating PLL parameters"). The emulator starts with clocks
 * already running, so this file is checked against the datasheet, not by the tests:
 *
 *  1. Resus off (2.15.5): a clock switch must not trigger the clk_sys resuscitation logic.
 *  2. XOSC (2.16.7): FREQ_RANGE 1_15MHZ (0xAA0), STARTUP.DELAY = ceil(12 MHz * 1 ms / 256) = 47,
 *     ENABLE = 0xFAB; wait STATUS.STABLE.
 *  3. clk_sys glitchlessly back to clk_ref (SRC = 0) and clk_ref to the XOSC (SRC = 2), waiting
 *     for each CLK_x_SELECTED (the one-hot of the chosen source) before going on: while clk_sys
 *     runs from clk_ref the PLL may be reprogrammed safely.
 *  4. PLL_SYS (2.18.2): reset it, REFDIV 1 (12 MHz reference), FBDIV 125 -> VCO 1500 MHz (within
 *     the 750-1600 MHz range), power up VCO and PLL (PWR.PD, PWR.VCOPD cleared), wait CS.LOCK,
 *     then POSTDIV1 6 and POSTDIV2 2 -> 1500 / 12 = 125 MHz, and power up the post dividers.
 *  5. clk_sys: DIV 1, AUXSRC = clksrc_pll_sys (changed only while SRC selects clk_ref: the aux
 *     mux is not glitchless), then SRC = aux; wait SELECTED bit 1.
 *  6. clk_peri (UART): AUXSRC clk_sys, ENABLE. It has no divider: 125 MHz.
 *  7. PLL_USB and clk_usb (2.15.3.1, 4.1.1: the USB controller needs exactly 48 MHz): REFDIV 1,
 *     FBDIV 100 -> VCO 1200 MHz, POSTDIV1 5, POSTDIV2 5 -> 48 MHz; clk_usb (no glitchless
 *     mux) is disabled while its AUXSRC is set to clksrc_pll_usb, DIV 1, then enabled.
 *  8. Watchdog tick (4.7.2): CYCLES = 12 clk_ref cycles -> 1 us ticks, ENABLE; the timer (4.6)
 *     counts these ticks, so without this step it does not count microseconds. */
#include "clocks.h"

#include "board_config.h"
#include "regs.h"
#include "resets.h"

#define XOSC_STARTUP_DELAY ((BOARD_XOSC_HZ / 1000u + 255u) / 256u)
#define PLL_SYS_REFDIV 1u
#define PLL_SYS_FBDIV 125u /* 12 MHz * 125 = 1500 MHz VCO */
#define PLL_SYS_POSTDIV1 6u
#define PLL_SYS_POSTDIV2 2u /* 1500 MHz / (6 * 2) = 125 MHz */
#define PLL_USB_FBDIV 100u  /* 12 MHz * 100 = 1200 MHz VCO */
#define PLL_USB_POSTDIV1 5u
#define PLL_USB_POSTDIV2 5u /* 1200 MHz / 25 = 48 MHz */
#define WATCHDOG_TICK_CYCLES (BOARD_XOSC_HZ / 1000000u)

_Static_assert(BOARD_XOSC_HZ / PLL_SYS_REFDIV * PLL_SYS_FBDIV / (PLL_SYS_POSTDIV1 * PLL_SYS_POSTDIV2) ==
                   BOARD_CLK_SYS_HZ,
               "PLL_SYS settings do not give BOARD_CLK_SYS_HZ");

static void xosc_start(void) {
  REG32(XOSC_CTRL) = XOSC_CTRL_FREQ_RANGE_1_15MHZ;
  REG32(XOSC_STARTUP) = XOSC_STARTUP_DELAY;
  REG32(XOSC_CTRL) = XOSC_CTRL_FREQ_RANGE_1_15MHZ | (XOSC_CTRL_ENABLE_VALUE << XOSC_CTRL_ENABLE_LSB);
  while ((REG32(XOSC_STATUS) & XOSC_STATUS_STABLE) == 0u) {}
}

_Static_assert(BOARD_XOSC_HZ* PLL_USB_FBDIV / (PLL_USB_POSTDIV1 * PLL_USB_POSTDIV2) == 48000000u,
               "PLL_USB settings do not give 48 MHz");

/* 2.18.2: reset, dividers, power up VCO and PLL, wait for lock, post dividers, power them up. */
static void pll_start(uint32_t base, uint32_t reset_bit, uint32_t fbdiv, uint32_t postdiv1, uint32_t postdiv2) {
  resets_cycle(reset_bit);
  REG32(PLL_CS(base)) = 1u; /* REFDIV */
  REG32(PLL_FBDIV_INT(base)) = fbdiv;
  REG32_CLR(PLL_PWR(base)) = PLL_PWR_PD | PLL_PWR_VCOPD;
  while ((REG32(PLL_CS(base)) & PLL_CS_LOCK) == 0u) {}
  REG32(PLL_PRIM(base)) = (postdiv1 << PLL_PRIM_POSTDIV1_LSB) | (postdiv2 << PLL_PRIM_POSTDIV2_LSB);
  REG32_CLR(PLL_PWR(base)) = PLL_PWR_POSTDIVPD;
}

static void pll_sys_start(void) {
  _Static_assert(PLL_SYS_REFDIV == 1u, "pll_start sets REFDIV 1");
  pll_start(PLL_SYS_BASE, RESET_PLL_SYS, PLL_SYS_FBDIV, PLL_SYS_POSTDIV1, PLL_SYS_POSTDIV2);
}

void clocks_init(void) {
  REG32(CLK_SYS_RESUS_CTRL) = 0u;
  xosc_start();

  REG32_CLR(CLK_SYS_CTRL) = CLK_SYS_CTRL_SRC_BITS;
  while ((REG32(CLK_SYS_SELECTED) & 0x1u) == 0u) {}
  REG32(CLK_REF_CTRL) = CLK_REF_CTRL_SRC_XOSC << CLK_REF_CTRL_SRC_LSB;
  while ((REG32(CLK_REF_SELECTED) & (1u << CLK_REF_CTRL_SRC_XOSC)) == 0u) {}
  REG32(CLK_REF_DIV) = 1u << CLK_DIV_INT_LSB;

  pll_sys_start();

  REG32(CLK_SYS_DIV) = 1u << CLK_DIV_INT_LSB;
  REG32(CLK_SYS_CTRL) = CLK_SYS_CTRL_AUXSRC_PLL_SYS << CLK_SYS_CTRL_AUXSRC_LSB;
  REG32(CLK_SYS_CTRL) = (CLK_SYS_CTRL_AUXSRC_PLL_SYS << CLK_SYS_CTRL_AUXSRC_LSB) | CLK_SYS_CTRL_SRC_AUX;
  while ((REG32(CLK_SYS_SELECTED) & (1u << CLK_SYS_CTRL_SRC_AUX)) == 0u) {}

  REG32(CLK_PERI_CTRL) = CLK_PERI_CTRL_ENABLE | (CLK_PERI_CTRL_AUXSRC_CLK_SYS << CLK_PERI_CTRL_AUXSRC_LSB);

  pll_start(PLL_USB_BASE, RESET_PLL_USB, PLL_USB_FBDIV, PLL_USB_POSTDIV1, PLL_USB_POSTDIV2);
  REG32_CLR(CLK_USB_CTRL) = CLK_USB_CTRL_ENABLE;
  REG32(CLK_USB_DIV) = 1u << CLK_DIV_INT_LSB;
  REG32(CLK_USB_CTRL) = CLK_USB_CTRL_AUXSRC_PLL_USB << CLK_USB_CTRL_AUXSRC_LSB;
  REG32_SET(CLK_USB_CTRL) = CLK_USB_CTRL_ENABLE;

  REG32(WATCHDOG_TICK) = WATCHDOG_TICK_ENABLE | WATCHDOG_TICK_CYCLES;
}

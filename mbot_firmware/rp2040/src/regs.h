/* RP2040 register addresses and the bit fields this firmware uses, written from the RP2040
 * datasheet (Raspberry Pi Ltd, build-date 2021 onwards); each block cites its section. Only
 * board files include this header. */
#ifndef MBOT_RP2040_REGS_H
#define MBOT_RP2040_REGS_H

#include <stdint.h>

#define REG32(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

/* 2.1.2 Atomic register access: each APB/AHB peripheral register has aliases at +0x1000 (XOR),
 * +0x2000 (bitmask set) and +0x3000 (bitmask clear). Not for SIO (which has its own). */
#define ALIAS_XOR 0x1000u
#define ALIAS_SET 0x2000u
#define ALIAS_CLR 0x3000u
#define REG32_SET(addr) REG32((uintptr_t)(addr) + ALIAS_SET)
#define REG32_CLR(addr) REG32((uintptr_t)(addr) + ALIAS_CLR)

/* ---- 2.2 Address map ---- */
#define XIP_BASE 0x10000000u
#define SRAM_BASE 0x20000000u
#define SRAM_END 0x20042000u
#define SYSINFO_BASE 0x40000000u
#define CLOCKS_BASE 0x40008000u
#define RESETS_BASE 0x4000C000u
#define IO_BANK0_BASE 0x40014000u
#define PADS_BANK0_BASE 0x4001C000u
#define XOSC_BASE 0x40024000u
#define PLL_SYS_BASE 0x40028000u
#define PLL_USB_BASE 0x4002C000u
#define UART0_BASE 0x40034000u
#define I2C0_BASE 0x40044000u
#define PWM_BASE 0x40050000u
#define TIMER_BASE 0x40054000u
#define WATCHDOG_BASE 0x40058000u
#define XIP_SSI_BASE 0x18000000u
#define SIO_BASE 0xD0000000u
#define USBCTRL_DPRAM_BASE 0x50100000u
#define USBCTRL_REGS_BASE 0x50110000u
#define PPB_BASE 0xE0000000u

/* ---- 2.14 Subsystem resets: RESETS ---- */
#define RESETS_RESET (RESETS_BASE + 0x0u)
#define RESETS_RESET_DONE (RESETS_BASE + 0x8u)
#define RESET_I2C0 (1u << 3)
#define RESET_IO_BANK0 (1u << 5)
#define RESET_PADS_BANK0 (1u << 8)
#define RESET_PLL_SYS (1u << 12)
#define RESET_PLL_USB (1u << 13)
#define RESET_PWM (1u << 14)
#define RESET_TIMER (1u << 21)
#define RESET_UART0 (1u << 22)
#define RESET_USBCTRL (1u << 24)

/* ---- 2.15 Clocks: CLOCKS ---- */
#define CLK_REF_CTRL (CLOCKS_BASE + 0x30u)
#define CLK_REF_DIV (CLOCKS_BASE + 0x34u)
#define CLK_REF_SELECTED (CLOCKS_BASE + 0x38u)
#define CLK_SYS_CTRL (CLOCKS_BASE + 0x3Cu)
#define CLK_SYS_DIV (CLOCKS_BASE + 0x40u)
#define CLK_SYS_SELECTED (CLOCKS_BASE + 0x44u)
#define CLK_PERI_CTRL (CLOCKS_BASE + 0x48u)
#define CLK_SYS_RESUS_CTRL (CLOCKS_BASE + 0x78u)
#define CLK_USB_CTRL (CLOCKS_BASE + 0x54u)
#define CLK_USB_DIV (CLOCKS_BASE + 0x58u)
#define CLK_USB_CTRL_ENABLE (1u << 11)
#define CLK_USB_CTRL_AUXSRC_LSB 5u /* 0 clksrc_pll_usb */
#define CLK_USB_CTRL_AUXSRC_PLL_USB 0u
#define CLK_REF_CTRL_SRC_LSB 0u /* 0 rosc_clksrc_ph, 1 aux, 2 xosc_clksrc */
#define CLK_REF_CTRL_SRC_BITS 0x3u
#define CLK_REF_CTRL_SRC_XOSC 2u
#define CLK_SYS_CTRL_SRC_BITS 0x1u /* 0 clk_ref, 1 clksrc_clk_sys_aux */
#define CLK_SYS_CTRL_SRC_AUX 1u
#define CLK_SYS_CTRL_AUXSRC_LSB 5u /* 0 clksrc_pll_sys */
#define CLK_SYS_CTRL_AUXSRC_BITS (0x7u << 5)
#define CLK_SYS_CTRL_AUXSRC_PLL_SYS 0u
#define CLK_PERI_CTRL_ENABLE (1u << 11)
#define CLK_PERI_CTRL_AUXSRC_LSB 5u /* 0 clk_sys */
#define CLK_PERI_CTRL_AUXSRC_CLK_SYS 0u
#define CLK_DIV_INT_LSB 8u /* CLK_x_DIV: integer part in bits 31:8 */

/* ---- 2.16 Crystal oscillator: XOSC ---- */
#define XOSC_CTRL (XOSC_BASE + 0x00u)
#define XOSC_STATUS (XOSC_BASE + 0x04u)
#define XOSC_STARTUP (XOSC_BASE + 0x0Cu)
#define XOSC_CTRL_FREQ_RANGE_1_15MHZ 0xAA0u
#define XOSC_CTRL_ENABLE_LSB 12u
#define XOSC_CTRL_ENABLE_VALUE 0xFABu
#define XOSC_STATUS_STABLE (1u << 31)

/* ---- 2.18 PLL: PLL_SYS ---- */
#define PLL_SYS_CS (PLL_SYS_BASE + 0x0u)
#define PLL_SYS_PWR (PLL_SYS_BASE + 0x4u)
#define PLL_SYS_FBDIV_INT (PLL_SYS_BASE + 0x8u)
#define PLL_SYS_PRIM (PLL_SYS_BASE + 0xCu)
/* PLL_USB has the same registers at its own base (2.18.4). */
#define PLL_CS(base) ((base) + 0x0u)
#define PLL_PWR(base) ((base) + 0x4u)
#define PLL_FBDIV_INT(base) ((base) + 0x8u)
#define PLL_PRIM(base) ((base) + 0xCu)
#define PLL_CS_LOCK (1u << 31)
#define PLL_PWR_PD (1u << 0)
#define PLL_PWR_POSTDIVPD (1u << 3)
#define PLL_PWR_VCOPD (1u << 5)
#define PLL_PRIM_POSTDIV1_LSB 16u
#define PLL_PRIM_POSTDIV2_LSB 12u

/* ---- 2.19.6.1 IO user bank: IO_BANK0 (GPIOn_CTRL at 8n + 4; interrupt registers) ---- */
#define IO_BANK0_GPIO_CTRL(n) (IO_BANK0_BASE + 8u * (n) + 4u)
#define IO_BANK0_INTR(i) (IO_BANK0_BASE + 0x0F0u + 4u * (i)) /* raw, 8 GPIOs per word */
#define IO_BANK0_PROC0_INTE(i) (IO_BANK0_BASE + 0x100u + 4u * (i))
#define IO_BANK0_PROC0_INTS(i) (IO_BANK0_BASE + 0x120u + 4u * (i))
#define GPIO_FUNC_UART 2u
#define GPIO_FUNC_I2C 3u
#define GPIO_FUNC_PWM 4u
#define GPIO_FUNC_SIO 5u
#define GPIO_IRQ_EDGE_LOW 0x4u /* per-GPIO 4-bit field: level low, level high, edge low, high */
#define GPIO_IRQ_EDGE_HIGH 0x8u

/* ---- 2.19.6.3 Pad control: PADS_BANK0 (GPIOn at 4 + 4n) ---- */
#define PADS_BANK0_GPIO(n) (PADS_BANK0_BASE + 4u + 4u * (n))
#define PADS_SLEWFAST (1u << 0)
#define PADS_SCHMITT (1u << 1)
#define PADS_PDE (1u << 2)
#define PADS_PUE (1u << 3)
#define PADS_DRIVE_4MA (1u << 4)
#define PADS_IE (1u << 6)
#define PADS_OD (1u << 7)

/* ---- 2.3.1.7 SIO: GPIO registers ---- */
#define SIO_GPIO_IN (SIO_BASE + 0x004u)
#define SIO_GPIO_OUT_SET (SIO_BASE + 0x014u)
#define SIO_GPIO_OUT_CLR (SIO_BASE + 0x018u)
#define SIO_GPIO_OUT_XOR (SIO_BASE + 0x01Cu)
#define SIO_GPIO_OE_SET (SIO_BASE + 0x024u)
#define SIO_GPIO_OE_CLR (SIO_BASE + 0x028u)

/* ---- 4.5 PWM (slice n at 0x14 n) ---- */
#define PWM_CH_CSR(s) (PWM_BASE + 0x14u * (s) + 0x00u)
#define PWM_CH_DIV(s) (PWM_BASE + 0x14u * (s) + 0x04u)
#define PWM_CH_CTR(s) (PWM_BASE + 0x14u * (s) + 0x08u)
#define PWM_CH_CC(s) (PWM_BASE + 0x14u * (s) + 0x0Cu)
#define PWM_CH_TOP(s) (PWM_BASE + 0x14u * (s) + 0x10u)
#define PWM_CSR_EN (1u << 0)
#define PWM_DIV_INT_LSB 4u /* DIV: 8.4 fixed point, INT bits 11:4, FRAC bits 3:0 */
#define PWM_CC_A_LSB 0u
#define PWM_CC_B_LSB 16u

/* ---- 4.6 Timer ---- */
#define TIMER_ALARM0 (TIMER_BASE + 0x10u)
#define TIMER_ARMED (TIMER_BASE + 0x20u)
#define TIMER_TIMERAWH (TIMER_BASE + 0x24u)
#define TIMER_TIMERAWL (TIMER_BASE + 0x28u)
#define TIMER_INTR (TIMER_BASE + 0x34u)
#define TIMER_INTE (TIMER_BASE + 0x38u)
#define TIMER_ALARM0_BIT (1u << 0)

/* ---- 4.7 Watchdog: tick generator for the timer ---- */
#define WATCHDOG_TICK (WATCHDOG_BASE + 0x2Cu)
#define WATCHDOG_TICK_ENABLE (1u << 9)
#define WATCHDOG_TICK_RUNNING (1u << 10)

/* ---- 4.2 UART (ARM PL011) ---- */
#define UART_DR(b) ((b) + 0x00u)
#define UART_FR(b) ((b) + 0x18u)
#define UART_IBRD(b) ((b) + 0x24u)
#define UART_FBRD(b) ((b) + 0x28u)
#define UART_LCR_H(b) ((b) + 0x2Cu)
#define UART_CR(b) ((b) + 0x30u)
#define UART_IFLS(b) ((b) + 0x34u)
#define UART_IMSC(b) ((b) + 0x38u)
#define UART_ICR(b) ((b) + 0x44u)
#define UART_DR_ERROR_BITS 0xF00u /* OE BE PE FE of the byte just read */
#define UART_FR_TXFF (1u << 5)
#define UART_FR_RXFE (1u << 4)
#define UART_LCR_H_WLEN_8 (3u << 5)
#define UART_LCR_H_FEN (1u << 4)
#define UART_CR_UARTEN (1u << 0)
#define UART_CR_TXE (1u << 8)
#define UART_CR_RXE (1u << 9)
#define UART_IMSC_RXIM (1u << 4)
#define UART_IMSC_TXIM (1u << 5)
#define UART_IMSC_RTIM (1u << 6)
#define UART_ICR_ALL 0x7FFu

/* ---- 4.3 I2C (Synopsys DW_apb_i2c) ---- */
#define I2C_CON(b) ((b) + 0x00u)
#define I2C_TAR(b) ((b) + 0x04u)
#define I2C_DATA_CMD(b) ((b) + 0x10u)
#define I2C_FS_SCL_HCNT(b) ((b) + 0x1Cu)
#define I2C_FS_SCL_LCNT(b) ((b) + 0x20u)
#define I2C_RAW_INTR_STAT(b) ((b) + 0x34u)
#define I2C_RX_TL(b) ((b) + 0x38u)
#define I2C_TX_TL(b) ((b) + 0x3Cu)
#define I2C_CLR_INTR(b) ((b) + 0x40u)
#define I2C_CLR_TX_ABRT(b) ((b) + 0x54u)
#define I2C_CLR_STOP_DET(b) ((b) + 0x60u)
#define I2C_ENABLE(b) ((b) + 0x6Cu)
#define I2C_STATUS(b) ((b) + 0x70u)
#define I2C_SDA_HOLD(b) ((b) + 0x7Cu)
#define I2C_ENABLE_STATUS(b) ((b) + 0x9Cu)
#define I2C_FS_SPKLEN(b) ((b) + 0xA0u)
#define I2C_CON_MASTER_MODE (1u << 0)
#define I2C_CON_SPEED_FAST (2u << 1)
#define I2C_CON_RESTART_EN (1u << 5)
#define I2C_CON_SLAVE_DISABLE (1u << 6)
#define I2C_CON_TX_EMPTY_CTRL (1u << 8)
#define I2C_DATA_CMD_READ (1u << 8)
#define I2C_DATA_CMD_STOP (1u << 9)
#define I2C_DATA_CMD_RESTART (1u << 10)
#define I2C_INTR_TX_ABRT (1u << 6)
#define I2C_INTR_STOP_DET (1u << 9)
#define I2C_STATUS_TFNF (1u << 1)
#define I2C_STATUS_RFNE (1u << 3)
#define I2C_ENABLE_ENABLE (1u << 0)

/* ---- 4.1 USB controller (device mode): registers at USBCTRL_REGS_BASE (4.1.4), and the DPRAM
 * (4.1.2.5): SETUP packet at 0, endpoint control words, buffer control words, buffers. ---- */
#define USB_ADDR_ENDP (USBCTRL_REGS_BASE + 0x00u)
#define USB_MAIN_CTRL (USBCTRL_REGS_BASE + 0x40u)
#define USB_SIE_CTRL (USBCTRL_REGS_BASE + 0x4Cu)
#define USB_SIE_STATUS (USBCTRL_REGS_BASE + 0x50u)
#define USB_BUFF_STATUS (USBCTRL_REGS_BASE + 0x58u)
#define USB_EP_STALL_ARM (USBCTRL_REGS_BASE + 0x68u)
#define USB_MUXING (USBCTRL_REGS_BASE + 0x74u)
#define USB_PWR (USBCTRL_REGS_BASE + 0x78u)
#define USB_INTE (USBCTRL_REGS_BASE + 0x90u)
#define USB_INTS (USBCTRL_REGS_BASE + 0x98u)
#define USB_MAIN_CTRL_CONTROLLER_EN (1u << 0)
#define USB_SIE_CTRL_EP0_INT_1BUF (1u << 29)
#define USB_SIE_CTRL_PULLUP_EN (1u << 16)
#define USB_SIE_STATUS_BUS_RESET (1u << 19)
#define USB_SIE_STATUS_SETUP_REC (1u << 17)
#define USB_SIE_STATUS_RESUME (1u << 11)
#define USB_SIE_STATUS_SUSPENDED (1u << 4)
#define USB_MUXING_TO_PHY (1u << 0)
#define USB_MUXING_SOFTCON (1u << 3)
#define USB_PWR_VBUS_DETECT (1u << 2)
#define USB_PWR_VBUS_DETECT_OVERRIDE_EN (1u << 3)
#define USB_INT_BUFF_STATUS (1u << 4)
#define USB_INT_BUS_RESET (1u << 12)
#define USB_INT_DEV_SUSPEND (1u << 14)
#define USB_INT_DEV_RESUME_FROM_HOST (1u << 15)
#define USB_INT_SETUP_REQ (1u << 16)
#define USB_EP_STALL_ARM_EP0_IN (1u << 0)
#define USB_EP_STALL_ARM_EP0_OUT (1u << 1)
#define USB_DPRAM_BYTES 4096u
#define USB_DPRAM_EP_IN_CTRL(n) (USBCTRL_DPRAM_BASE + 0x08u + 8u * ((n)-1u)) /* n >= 1 */
#define USB_DPRAM_EP_OUT_CTRL(n) (USBCTRL_DPRAM_BASE + 0x0Cu + 8u * ((n)-1u))
#define USB_DPRAM_EP_IN_BUF_CTRL(n) (USBCTRL_DPRAM_BASE + 0x80u + 8u * (n))
#define USB_DPRAM_EP_OUT_BUF_CTRL(n) (USBCTRL_DPRAM_BASE + 0x84u + 8u * (n))
#define USB_DPRAM_EP0_BUF 0x100u /* offset of EP0's buffer, shared by IN and OUT */
#define USB_EP_CTRL_ENABLE (1u << 31)
#define USB_EP_CTRL_DOUBLE_BUFFERED (1u << 30)
#define USB_EP_CTRL_INTERRUPT_PER_BUFF (1u << 29)
#define USB_EP_CTRL_TYPE_LSB 26u     /* 2 bulk, 3 interrupt */
#define USB_BUF_CTRL_FULL (1u << 15) /* per 16-bit half; buffer 1 in bits 31:16 */
#define USB_BUF_CTRL_LAST (1u << 14)
#define USB_BUF_CTRL_DATA1_PID (1u << 13)
#define USB_BUF_CTRL_RESET (1u << 12) /* lower half only: buffer selector back to 0 */
#define USB_BUF_CTRL_STALL (1u << 11) /* lower half only, both buffers */
#define USB_BUF_CTRL_AVAILABLE (1u << 10)
#define USB_BUF_CTRL_LEN_MASK 0x3FFu

/* ---- 2.4.8 Cortex-M0+ system registers (PPB) ---- */
#define SYST_CSR (PPB_BASE + 0xE010u)
#define SYST_RVR (PPB_BASE + 0xE014u)
#define SYST_CVR (PPB_BASE + 0xE018u)
#define SYST_CSR_ENABLE (1u << 0)
#define SYST_CSR_CLKSOURCE_CPU (1u << 2)
#define NVIC_ISER (PPB_BASE + 0xE100u)
#define NVIC_ICER (PPB_BASE + 0xE180u)
#define NVIC_ICPR (PPB_BASE + 0xE280u)
#define NVIC_IPR(n) (PPB_BASE + 0xE400u + 4u * ((n) / 4u))
#define SCB_VTOR (PPB_BASE + 0xED08u)

/* ---- 2.3.2 Interrupts: IRQ numbers ---- */
#define IRQ_TIMER_0 0u
#define IRQ_IO_BANK0 13u
#define IRQ_USBCTRL 5u
#define IRQ_UART0 20u

#endif

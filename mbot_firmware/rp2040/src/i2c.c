/* Fast-mode timing (4.3.14, and the I2C-bus spec's tLOW >= 1.3 us, tHIGH >= 0.6 us) at
 * clk_sys = 125 MHz (8 ns): LCNT 188 (1.50 us), HCNT 125 (1.00 us); the block adds its spike
 * filter and a fixed 7-cycle latency to the high phase, so SCL runs at about 375 kHz. Spike
 * suppression 11 cycles (88 ns, the spec's 50 ns filter with margin). SDA hold 38 cycles
 * (300 ns, the spec's tHD;DAT for fast mode without a bus-side hold).
 *
 * A transfer pushes the command words (each DATA_CMD write is one byte or one read request; the
 * first read carries RESTART and the last word carries STOP) whenever the TX FIFO has room, with
 * never more reads in flight than the RX FIFO holds; drains RX whenever it holds data; and stops
 * at the first abort (TX_ABRT, e.g. NACK), at STOP_DET after the last byte, or at the timeout.
 * TAR can only change while the block is disabled (4.3.10.2), so each transfer disables, sets
 * TAR, and enables again. */
#include "i2c.h"

#include <stdbool.h>

#include "board_config.h"
#include "gpio.h"
#include "regs.h"
#include "resets.h"
#include "timer.h"

#define I2C I2C0_BASE
#define I2C_FS_LCNT 188u
#define I2C_FS_HCNT 125u
#define I2C_SPKLEN 11u
#define I2C_SDA_TX_HOLD 38u
/* Generous per-transfer budget: 64 bytes take 1.5 ms at 375 kHz. */
#define I2C_TIMEOUT_US 5000u
#define I2C_RX_FIFO_DEPTH 16u /* 4.3.2: 16-entry TX and RX FIFOs */

static void i2c_disable(void) {
  REG32(I2C_ENABLE(I2C)) = 0u;
  while ((REG32(I2C_ENABLE_STATUS(I2C)) & I2C_ENABLE_ENABLE) != 0u) {}
}

void i2c_init(void) {
  resets_cycle(RESET_I2C0);
  i2c_disable();
  REG32(I2C_CON(I2C)) =
      I2C_CON_MASTER_MODE | I2C_CON_SPEED_FAST | I2C_CON_RESTART_EN | I2C_CON_SLAVE_DISABLE | I2C_CON_TX_EMPTY_CTRL;
  REG32(I2C_FS_SCL_HCNT(I2C)) = I2C_FS_HCNT;
  REG32(I2C_FS_SCL_LCNT(I2C)) = I2C_FS_LCNT;
  REG32(I2C_FS_SPKLEN(I2C)) = I2C_SPKLEN;
  REG32(I2C_SDA_HOLD(I2C)) = I2C_SDA_TX_HOLD;
  REG32(I2C_RX_TL(I2C)) = 0u;
  REG32(I2C_TX_TL(I2C)) = 0u;
  gpio_set_function(BOARD_I2C_SDA_PIN, GPIO_FUNC_I2C, GPIO_PULL_UP);
  gpio_set_function(BOARD_I2C_SCL_PIN, GPIO_FUNC_I2C, GPIO_PULL_UP);
}

static uint32_t command_word(const uint8_t *wdata, size_t wn, size_t rn, size_t k) {
  const size_t total = wn + rn;
  uint32_t word = (k < wn) ? wdata[k] : I2C_DATA_CMD_READ;
  if (k == wn && wn > 0u && rn > 0u) word |= I2C_DATA_CMD_RESTART;
  if (k + 1u == total) word |= I2C_DATA_CMD_STOP;
  return word;
}

i2c_result_t i2c_transfer(uint8_t addr, const uint8_t *wdata, size_t wn, uint8_t *rdata, size_t rn) {
  if (wn + rn == 0u) return I2C_OK;
  i2c_disable();
  REG32(I2C_TAR(I2C)) = addr;
  (void)REG32(I2C_CLR_INTR(I2C)); /* reading clears every interrupt source and the abort cause */
  REG32(I2C_ENABLE(I2C)) = I2C_ENABLE_ENABLE;

  const size_t total = wn + rn;
  size_t sent = 0u;
  size_t received = 0u;
  const uint64_t deadline = timer_now_us() + I2C_TIMEOUT_US;
  i2c_result_t result = I2C_OK;
  for (;;) {
    const uint32_t raw = REG32(I2C_RAW_INTR_STAT(I2C));
    if (raw & I2C_INTR_TX_ABRT) {
      (void)REG32(I2C_CLR_TX_ABRT(I2C));
      result = I2C_NACK;
      break;
    }
    /* After an abort the block discards commands until TX_ABRT is cleared: stop pushing. A
     * read request is pushed only while the RX FIFO has room for its byte: with
     * RX_FIFO_FULL_HLD_CTRL clear the block would otherwise overrun it (RX_OVER, byte lost). */
    while (sent < total && (REG32(I2C_STATUS(I2C)) & I2C_STATUS_TFNF) != 0u &&
           (REG32(I2C_RAW_INTR_STAT(I2C)) & I2C_INTR_TX_ABRT) == 0u &&
           (sent < wn || (sent - wn) - received < I2C_RX_FIFO_DEPTH)) {
      REG32(I2C_DATA_CMD(I2C)) = command_word(wdata, wn, rn, sent);
      sent += 1u;
    }
    while (received < rn && (REG32(I2C_STATUS(I2C)) & I2C_STATUS_RFNE) != 0u) {
      rdata[received] = (uint8_t)REG32(I2C_DATA_CMD(I2C));
      received += 1u;
    }
    if (sent == total && received == rn && (raw & I2C_INTR_STOP_DET) != 0u) break;
    if (timer_now_us() > deadline) {
      result = I2C_TIMEOUT;
      break;
    }
  }
  (void)REG32(I2C_CLR_STOP_DET(I2C));
  return result;
}

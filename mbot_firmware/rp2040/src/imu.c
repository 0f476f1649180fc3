#include "imu.h"

#include <stddef.h>

#include "i2c.h"
#include "timer.h"

#define ICM_ADDR_AD0_LOW 0x68u
#define ICM_ADDR_AD0_HIGH 0x69u
#define ICM_WHO_AM_I_VALUE 0xEAu
/* User bank 0 */
#define ICM_B0_WHO_AM_I 0x00u
#define ICM_B0_PWR_MGMT_1 0x06u   /* bit 6 SLEEP, bits 2:0 CLKSEL (1 = best available) */
#define ICM_B0_PWR_MGMT_2 0x07u   /* 0 = every accel and gyro axis on */
#define ICM_B0_ACCEL_XOUT_H 0x2Du /* accel x,y,z, gyro x,y,z, temp: 14 bytes, big-endian */
#define ICM_REG_BANK_SEL 0x7Fu    /* in every bank; bank number in bits 5:4 */
/* User bank 2 */
#define ICM_B2_GYRO_SMPLRT_DIV 0x00u
#define ICM_B2_GYRO_CONFIG_1 0x01u /* DLPFCFG 5:3, FS_SEL 2:1, FCHOICE 0 */
#define ICM_B2_ACCEL_SMPLRT_DIV_2 0x11u
#define ICM_B2_ACCEL_CONFIG 0x14u /* DLPFCFG 5:3, FS_SEL 2:1, FCHOICE 0 */

#define ICM_PWR_MGMT_1_CLKSEL_AUTO 0x01u
#define ICM_CONFIG_DLPF3_FS1 ((3u << 3) | (1u << 1) | 1u) /* DLPF ~51 Hz, range 1, DLPF on */
#define ICM_SMPLRT_DIV_102HZ 10u                          /* 1125 Hz / (1 + 10) */

/* Sensitivities for range 1: gyro 65.5 LSB per dps, accel 8192 LSB per g; temperature
 * T = (raw - RoomTemp_Offset) / 333.87 + 21 degC with RoomTemp_Offset = 0. */
#define ICM_GYRO_RADPS_PER_LSB (3.14159265358979f / 180.0f / 65.5f)
#define ICM_ACCEL_MPS2_PER_LSB (9.80665f / 8192.0f)
#define ICM_TEMP_LSB_PER_C 333.87f
#define ICM_TEMP_AT_ZERO_C 21.0f

static uint8_t g_addr;
static bool g_present;

static bool write_reg(uint8_t reg, uint8_t value) {
  const uint8_t bytes[2] = {reg, value};
  return i2c_transfer(g_addr, bytes, 2u, NULL, 0u) == I2C_OK;
}

static bool read_regs(uint8_t reg, uint8_t *out, size_t n) { return i2c_transfer(g_addr, &reg, 1u, out, n) == I2C_OK; }

static bool select_bank(uint8_t bank) { return write_reg(ICM_REG_BANK_SEL, (uint8_t)(bank << 4)); }

static bool probe(uint8_t addr) {
  g_addr = addr;
  uint8_t who = 0u;
  return select_bank(0u) && read_regs(ICM_B0_WHO_AM_I, &who, 1u) && who == ICM_WHO_AM_I_VALUE;
}

bool imu_init(void) {
  g_present = false;
  if (!probe(ICM_ADDR_AD0_LOW) && !probe(ICM_ADDR_AD0_HIGH)) return false;
  if (!write_reg(ICM_B0_PWR_MGMT_1, ICM_PWR_MGMT_1_CLKSEL_AUTO)) return false; /* leave sleep */
  timer_delay_us(20000u); /* gyro start-up (datasheet table 1: 35 ms typ. to full accuracy;
                             readings settle while the firmware finishes booting) */
  g_present = write_reg(ICM_B0_PWR_MGMT_2, 0u) && select_bank(2u) &&
              write_reg(ICM_B2_GYRO_SMPLRT_DIV, ICM_SMPLRT_DIV_102HZ) &&
              write_reg(ICM_B2_GYRO_CONFIG_1, ICM_CONFIG_DLPF3_FS1) &&
              write_reg(ICM_B2_ACCEL_SMPLRT_DIV_2, ICM_SMPLRT_DIV_102HZ) &&
              write_reg(ICM_B2_ACCEL_CONFIG, ICM_CONFIG_DLPF3_FS1) && select_bank(0u);
  return g_present;
}

static float be16(const uint8_t *p) { return (float)(int16_t)(((uint16_t)p[0] << 8) | p[1]); }

bool imu_read(imu_sample_t *s) {
  uint8_t raw[14];
  if (!g_present) return false;
  if (!read_regs(ICM_B0_ACCEL_XOUT_H, raw, sizeof raw)) return false;
  for (size_t i = 0; i < 3u; ++i) {
    s->accel_mps2[i] = be16(raw + 2u * i) * ICM_ACCEL_MPS2_PER_LSB;
    s->gyro_radps[i] = be16(raw + 6u + 2u * i) * ICM_GYRO_RADPS_PER_LSB;
  }
  s->temp_c = be16(raw + 12u) / ICM_TEMP_LSB_PER_C + ICM_TEMP_AT_ZERO_C;
  return true;
}

#include "mbot_app/bhi160b.h"

#include <string.h>

#include "mbot_protocol/messages.h"

#define UPLOAD_CHUNK_BYTES 32u
#define RESET_SETTLE_US 10000u
#define START_POLL_US 1000u
#define ACK_POLL_US 100u
#define READ_BUFFER_BYTES (MBOT_BHI160B_MAX_EVENT_BYTES + MBOT_BHI160B_BUFFER_BYTES)

/* The status message carries the result as imu_load, so the protocol holds the one name table. */
_Static_assert(MBOT_BHI160B_OK == MBOT_IMU_LOAD_OK && MBOT_BHI160B_BUS_ERROR == MBOT_IMU_LOAD_MAX &&
                   MBOT_BHI160B_CRC_MISMATCH == 5,
               "mbot_bhi160b_result_t must keep the values of status.imu_load");

const char *mbot_bhi160b_result_str(mbot_bhi160b_result_t result) {
  return result == MBOT_BHI160B_OK ? "loaded" : mbot_imu_load_str((uint8_t)result);
}

mbot_bhi160b_config_t mbot_bhi160b_default_config(void) {
  const mbot_bhi160b_config_t c = {100u, 4u, 500u, 500000u, 50000u, 200u, 5u};
  return c;
}

static bool write_u8(const mbot_bhi160b_bus_t *bus, uint8_t reg, uint8_t value) {
  return bus->write(bus->ctx, reg, &value, 1u);
}

bool mbot_bhi160b_detect(const mbot_bhi160b_bus_t *bus) {
  uint8_t id = 0u;
  return bus != NULL && bus->read(bus->ctx, MBOT_BHI160B_REG_PRODUCT_ID, &id, 1u) && id == MBOT_BHI160B_PRODUCT_ID;
}

static mbot_bhi160b_result_t upload(mbot_bhi160b_t *dev, const mbot_bhi160b_patch_t *patch) {
  const mbot_bhi160b_bus_t *bus = &dev->bus;
  const uint8_t zero_addr[2] = {0u, 0u};
  if (!write_u8(bus, MBOT_BHI160B_REG_RESET_REQUEST, 1u)) return MBOT_BHI160B_BUS_ERROR;
  bus->delay_us(bus->ctx, RESET_SETTLE_US);
  if (!write_u8(bus, MBOT_BHI160B_REG_CHIP_CONTROL, MBOT_BHI160B_CHIP_CTRL_HOST_UPLOAD) ||
      !bus->write(bus->ctx, MBOT_BHI160B_REG_UPLOAD_ADDR, zero_addr, 2u)) {
    return MBOT_BHI160B_BUS_ERROR;
  }
  uint8_t chunk[UPLOAD_CHUNK_BYTES];
  for (size_t offset = 0u; offset < patch->payload_bytes; offset += UPLOAD_CHUNK_BYTES) {
    const size_t n = mbot_bhi160b_patch_bus_bytes(patch, offset, chunk, sizeof chunk);
    if (!bus->write(bus->ctx, MBOT_BHI160B_REG_UPLOAD_DATA, chunk, n)) {
      return MBOT_BHI160B_BUS_ERROR;
    }
  }
  uint8_t crc[4];
  if (!bus->read(bus->ctx, MBOT_BHI160B_REG_UPLOAD_CRC, crc, 4u)) return MBOT_BHI160B_BUS_ERROR;
  dev->crc_chip = (uint32_t)crc[0] | ((uint32_t)crc[1] << 8) | ((uint32_t)crc[2] << 16) | ((uint32_t)crc[3] << 24);
  if (dev->crc_chip != patch->crc) {
    (void)write_u8(bus, MBOT_BHI160B_REG_CHIP_CONTROL, 0u); /* leave upload mode, CPU halted */
    return MBOT_BHI160B_CRC_MISMATCH;
  }
  return write_u8(bus, MBOT_BHI160B_REG_CHIP_CONTROL, MBOT_BHI160B_CHIP_CTRL_CPU_RUN) ? MBOT_BHI160B_OK
                                                                                      : MBOT_BHI160B_BUS_ERROR;
}

/* Parses buf[0..n) into pending and the totals; keeps a cut event in carry. */
static void parse_read(mbot_bhi160b_t *dev, const uint8_t *buf, size_t n, bool *discard) {
  mbot_bhi160b_events_t got;
  memset(&got, 0, sizeof got);
  size_t used = 0u;
  const mbot_bhi160b_parse_end_t end = mbot_bhi160b_parse(buf, n, &got, &used);
  dev->carry_bytes = 0u;
  if (end == MBOT_BHI160B_PARSE_INCOMPLETE) {
    dev->carry_bytes = (uint8_t)(n - used);
    memmove(dev->carry, buf + used, dev->carry_bytes);
  } else if (end == MBOT_BHI160B_PARSE_UNKNOWN_ID) {
    dev->stats.unknown_id_stops += 1u;
    *discard = true;
  }
  mbot_bhi160b_events_t *sums[2] = {&dev->pending, &dev->stats.events};
  for (size_t s = 0u; s < 2u; ++s) {
    mbot_bhi160b_events_t *e = sums[s];
    for (size_t i = 0u; i < 3u; ++i) {
      e->gyro_sum[i] += got.gyro_sum[i];
      e->accel_sum[i] += got.accel_sum[i];
    }
    e->gyro_count += got.gyro_count;
    e->accel_count += got.accel_count;
    e->other_events += got.other_events;
    e->timestamp_events += got.timestamp_events;
    e->meta_events += got.meta_events;
    e->fifo_overflows += got.fifo_overflows;
    e->initialized += got.initialized;
    e->padding_bytes += got.padding_bytes;
  }
}

/* One bounded read of the FIFO (see the header). */
static bool read_fifo(mbot_bhi160b_t *dev) {
  const mbot_bhi160b_bus_t *bus = &dev->bus;
  if (dev->transfer_left == 0u) {
    if (!bus->int_asserted(bus->ctx)) return true;
    uint8_t count[2];
    if (!bus->read(bus->ctx, MBOT_BHI160B_REG_BYTES_REMAINING, count, 2u)) return false;
    dev->transfer_left = (uint16_t)(count[0] | ((uint16_t)count[1] << 8));
    dev->transfer_offset = 0u;
    dev->carry_bytes = 0u;
  }
  uint32_t budget = dev->config.max_bytes_per_poll;
  bool discard = false;
  uint8_t buf[READ_BUFFER_BYTES];
  while (dev->transfer_left > 0u && budget > 0u) {
    const uint8_t start = (uint8_t)(dev->transfer_offset % MBOT_BHI160B_BUFFER_BYTES);
    uint32_t n = MBOT_BHI160B_BUFFER_BYTES - start;
    if (n > dev->transfer_left) n = dev->transfer_left;
    if (n > budget) n = budget;
    const size_t carried = discard ? 0u : dev->carry_bytes;
    memcpy(buf, dev->carry, carried);
    if (!bus->read(bus->ctx, (uint8_t)(MBOT_BHI160B_REG_BUFFER + start), buf + carried, n)) {
      dev->transfer_left = 0u; /* the chip's transfer state is unknown: start over */
      dev->carry_bytes = 0u;
      return false;
    }
    dev->transfer_offset = (uint16_t)(dev->transfer_offset + n);
    dev->transfer_left = (uint16_t)(dev->transfer_left - n);
    budget -= n;
    if (!discard) parse_read(dev, buf, carried + n, &discard);
  }
  if (dev->transfer_left == 0u) dev->carry_bytes = 0u; /* events never span transfers */
  return true;
}

static bool set_sensor(mbot_bhi160b_t *dev, uint8_t sensor_id, uint16_t range) {
  const mbot_bhi160b_bus_t *bus = &dev->bus;
  const uint16_t rate = dev->config.rate_hz;
  const uint8_t params[8] = {(uint8_t)rate,  (uint8_t)(rate >> 8), 0u, 0u, 0u, 0u,
                             (uint8_t)range, (uint8_t)(range >> 8)};
  const uint8_t request = (uint8_t)(MBOT_BHI160B_PARAM_SENSOR_CONFIG(sensor_id) | MBOT_BHI160B_PARAM_WRITE_FLAG);
  if (!bus->write(bus->ctx, MBOT_BHI160B_REG_PARAM_WRITE, params, sizeof params) ||
      !write_u8(bus, MBOT_BHI160B_REG_PARAM_PAGE, MBOT_BHI160B_PARAM_PAGE_SENSORS) ||
      !write_u8(bus, MBOT_BHI160B_REG_PARAM_REQUEST, request)) {
    return false;
  }
  bool acked = false;
  for (uint32_t waited = 0u; waited <= dev->config.ack_timeout_us; waited += ACK_POLL_US) {
    uint8_t ack = 0u;
    if (!bus->read(bus->ctx, MBOT_BHI160B_REG_PARAM_ACK, &ack, 1u)) return false;
    if (ack == request) {
      acked = true;
      break;
    }
    bus->delay_us(bus->ctx, ACK_POLL_US);
  }
  return write_u8(bus, MBOT_BHI160B_REG_PARAM_REQUEST, 0u) && write_u8(bus, MBOT_BHI160B_REG_PARAM_PAGE, 0u) && acked;
}

static mbot_bhi160b_result_t start(mbot_bhi160b_t *dev, const uint8_t *image, size_t len) {
  const mbot_bhi160b_bus_t *bus = &dev->bus;
  if (!mbot_bhi160b_detect(bus)) return MBOT_BHI160B_NOT_FOUND;
  mbot_bhi160b_patch_t patch;
  const mbot_bhi160b_patch_status_t ps = mbot_bhi160b_patch_parse(image, len, &patch);
  if (ps == MBOT_BHI160B_PATCH_EMPTY) return MBOT_BHI160B_NO_PATCH;
  if (ps != MBOT_BHI160B_PATCH_OK) return MBOT_BHI160B_PATCH_INVALID;
  dev->crc_expected = patch.crc;
  uint8_t rom[2];
  if (!bus->read(bus->ctx, MBOT_BHI160B_REG_ROM_VERSION, rom, 2u)) return MBOT_BHI160B_BUS_ERROR;
  const uint16_t rom_version = (uint16_t)(rom[0] | ((uint16_t)rom[1] << 8));
  if (patch.expected_rom != 0u && rom_version != patch.expected_rom) {
    return MBOT_BHI160B_ROM_MISMATCH;
  }
  const mbot_bhi160b_result_t up = upload(dev, &patch);
  if (up != MBOT_BHI160B_OK) return up;
  for (uint32_t waited = 0u; dev->stats.events.initialized == 0u; waited += START_POLL_US) {
    if (waited > dev->config.start_timeout_us) return MBOT_BHI160B_NOT_STARTED;
    if (!read_fifo(dev)) return MBOT_BHI160B_BUS_ERROR;
    if (dev->stats.events.initialized == 0u && dev->transfer_left == 0u) {
      bus->delay_us(bus->ctx, START_POLL_US);
    }
  }
  if (!set_sensor(dev, MBOT_BHI160B_ID_ACCEL, dev->config.accel_range_g) ||
      !set_sensor(dev, MBOT_BHI160B_ID_GYRO, dev->config.gyro_range_dps)) {
    return MBOT_BHI160B_CONFIG_FAILED;
  }
  memset(&dev->pending, 0, sizeof dev->pending);
  return MBOT_BHI160B_OK;
}

mbot_bhi160b_result_t mbot_bhi160b_start(mbot_bhi160b_t *dev, const mbot_bhi160b_bus_t *bus, const uint8_t *image,
                                         size_t len, const mbot_bhi160b_config_t *config) {
  if (dev == NULL || bus == NULL) return MBOT_BHI160B_NOT_FOUND;
  memset(dev, 0, sizeof *dev);
  dev->bus = *bus;
  dev->config = config != NULL ? *config : mbot_bhi160b_default_config();
  if (dev->config.max_bytes_per_poll == 0u) dev->config.max_bytes_per_poll = 1u;
  dev->result = start(dev, image, len);
  return dev->result;
}

bool mbot_bhi160b_poll(mbot_bhi160b_t *dev) {
  if (dev == NULL || dev->result != MBOT_BHI160B_OK) return false;
  const bool ok = read_fifo(dev);
  if (!ok) dev->stats.bus_errors += 1u;
  return ok;
}

bool mbot_bhi160b_sample(mbot_bhi160b_t *dev, mbot_board_imu_t *out) {
  if (dev == NULL || out == NULL || dev->result != MBOT_BHI160B_OK) return false;
  mbot_bhi160b_events_t *p = &dev->pending;
  if (p->gyro_count > 0u) {
    for (size_t i = 0u; i < 3u; ++i) {
      const float mean = (float)p->gyro_sum[i] / (float)p->gyro_count;
      dev->sample.gyro_radps[i] = mbot_bhi160b_gyro_radps(mean, dev->config.gyro_range_dps);
    }
    dev->polls_without_gyro = 0u;
    dev->have_sample = true;
  } else if (dev->polls_without_gyro < UINT16_MAX) {
    dev->polls_without_gyro += 1u;
  }
  if (p->accel_count > 0u) {
    for (size_t i = 0u; i < 3u; ++i) {
      const float mean = (float)p->accel_sum[i] / (float)p->accel_count;
      dev->sample.accel_mps2[i] = mbot_bhi160b_accel_mps2(mean, dev->config.accel_range_g);
    }
  }
  dev->sample.temp_c = 0.0f;
  memset(p, 0, sizeof *p);
  if (!dev->have_sample || dev->polls_without_gyro > dev->config.stale_polls) return false;
  *out = dev->sample;
  return true;
}

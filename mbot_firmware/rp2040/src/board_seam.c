/* The RP2040 implementation of the portable firmware's board seam (mbot_app/board.h). */
#include "mbot_app/board.h"

#include "encoders.h"
#include "fram.h"
#include "imus.h"
#include "motors.h"
#include "uart.h"
#include "usb.h"

void mbot_board_read_encoders(int32_t *left_ticks, int32_t *right_ticks) { encoders_read(left_ticks, right_ticks); }

bool mbot_board_read_imu(mbot_board_imu_t *sample) { return imus_read(sample); }

void mbot_board_set_duty(float left, float right) { motors_set_duty(left, right); }

bool mbot_board_storage_read(uint16_t addr, uint8_t *out, size_t n) { return fram_read(addr, out, n); }

bool mbot_board_storage_write(uint16_t addr, const uint8_t *data, size_t n) { return fram_write(addr, data, n); }

/* Both host links (main.c): UART0 always, the USB data function while a host holds DTR. */
bool mbot_board_link_send(const uint8_t *bytes, size_t n) {
  const bool uart_ok = uart_write(bytes, n) == n;
  const bool usb_ok = usb_data_write(bytes, n);
  return uart_ok || usb_ok;
}

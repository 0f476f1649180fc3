/* The MBot control board (RP2040) as this firmware uses it: pins, clock, rates and wiring
 * polarities. Pin numbers from the public MBot firmware (see README.md). */
#ifndef MBOT_RP2040_BOARD_CONFIG_H
#define MBOT_RP2040_BOARD_CONFIG_H

/* Clocks (clocks.c): 12 MHz crystal, clk_sys = clk_peri = 125 MHz. */
#define BOARD_XOSC_HZ 12000000u
#define BOARD_CLK_SYS_HZ 125000000u
#define BOARD_CLK_PERI_HZ BOARD_CLK_SYS_HZ

/* Host link: UART0, 8N1. 921600 baud carries the 100 Hz telemetry with headroom (README). */
#define BOARD_UART_TX_PIN 0u
#define BOARD_UART_RX_PIN 1u
#define BOARD_UART_BAUD 921600u

/* I2C0: the IMU (BHI160B at 0x28/0x29 on today's board, or an ICM-20948 at 0x68/0x69) and the
 * MB85RC04V FRAM. The BHI160B's interrupt output (active high) is on GPIO22. */
#define BOARD_I2C_SDA_PIN 4u
#define BOARD_I2C_SCL_PIN 5u
#define BOARD_I2C_HZ 400000u
#define BOARD_IMU_INT_PIN 22u

/* Motors: PWM (slice 1, A = GPIO2, B = GPIO3) at 10 kHz, direction on GPIO14/15. M0 is left. */
#define BOARD_LEFT_PWM_PIN 2u
#define BOARD_RIGHT_PWM_PIN 3u
#define BOARD_LEFT_DIR_PIN 14u
#define BOARD_RIGHT_DIR_PIN 15u
#define BOARD_PWM_HZ 10000u
/* +1: positive duty drives DIR high; the right motor is mounted mirrored, so it drives the robot
 * forward with DIR low. */
#define BOARD_LEFT_MOTOR_POLARITY 1
#define BOARD_RIGHT_MOTOR_POLARITY (-1)

/* Quadrature encoders: A/B of ENC0 (left) and ENC1 (right). Encoder polarity (right = -1) is a
 * parameter of the drive (mbot_drive_default_config). */
#define BOARD_LEFT_ENC_A_PIN 6u
#define BOARD_LEFT_ENC_B_PIN 7u
#define BOARD_RIGHT_ENC_A_PIN 8u
#define BOARD_RIGHT_ENC_B_PIN 9u

#define BOARD_LED_PIN 25u

/* Control loop period (timer alarm 0): 100 Hz, the rate the wheel controller's kd needs. */
#define BOARD_LOOP_PERIOD_US 10000u

#endif

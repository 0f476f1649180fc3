/* The RP2040 USB controller in device mode (datasheet 4.1), driven by the portable USB logic
 * (mbot_firmware/usb): the stock MBot composite of two CDC ACM functions. Function 0 (interfaces
 * 0/1, /dev/mbot_tty) is the text console, function 1 (interfaces 2/3, /dev/mbot_lcm) carries
 * the serial protocol. Everything happens in the USBCTRL interrupt and in the calls below, with
 * interrupts masked where they touch shared state; nothing ever waits for the host.
 *
 * Data function policy: frames are queued only while the host holds DTR (an open port, as
 * Linux's cdc-acm raises it on open); with DTR low they are counted and dropped, so a host that
 * opens the port later gets current telemetry, not a stale backlog (pico-sdk's stdio USB, which
 * the stock firmware uses, also writes nothing without DTR). Received bytes are accepted with DTR
 * high or low. The console queues its text regardless and sends it when the host reads, so the
 * boot banner waits for the first reader. */
#ifndef MBOT_RP2040_USB_H
#define MBOT_RP2040_USB_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define USB_DATA_TX_RING_BYTES 4096u
#define USB_DATA_RX_RING_BYTES 1024u
#define USB_CONSOLE_TX_RING_BYTES 2048u
#define USB_CONSOLE_RX_RING_BYTES 128u

typedef struct usb_stats {
  uint32_t setups;
  uint32_t stalled_requests;
  uint32_t bus_resets;
  uint32_t suspends;
  uint32_t resumes;
  uint32_t configurations;
  uint32_t data_tx_no_host;   /* frames dropped: not configured or DTR low */
  uint32_t data_tx_full;      /* frames dropped: TX ring full (host reading too slowly) */
  uint32_t console_tx_full;   /* console writes dropped: ring full */
  uint32_t data_rx_throttled; /* times the OUT endpoint was left NAKing: RX ring too full */
  uint32_t data_rx_lost;      /* received bytes that did not fit (never expected: flow control) */
  bool configured;
  bool suspended;
  bool data_dtr;
  uint32_t data_opens; /* DTR rising edges on the data function */
} usb_stats_t;

/* Resets the controller, connects (D+ pull-up). clk_usb must run at 48 MHz (clocks_init). */
void usb_init(void);

/* Queues one whole frame on the data function; false (nothing queued, counted) if no host
 * holds DTR or it does not fit. */
bool usb_data_write(const uint8_t *bytes, size_t n);

/* Moves up to cap received data-function bytes out; re-opens the OUT endpoint when room frees. */
size_t usb_data_read(uint8_t *out, size_t cap);
bool usb_data_rx_pending(void);

/* Queues console text (all or nothing, counted when dropped). */
bool usb_console_write(const char *text, size_t n);

usb_stats_t usb_stats(void);

#endif

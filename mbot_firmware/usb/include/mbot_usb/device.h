/* The USB device's protocol logic: standard requests (USB 2.0 chapter 9.4), the CDC ACM class
 * requests of both functions (CDC PSTN 1.2 section 6.3: line coding, control line state,
 * break) and endpoint 0's control transfer stages. Pure logic: the board layer passes in bus
 * events and completed endpoint-0 packets and carries out the returned action on the
 * hardware; it reads the state (address, configuration, DTR) from the struct.
 *
 * Control transfers (USB 2.0 8.5.3): SETUP, an optional data stage in 64-byte packets starting
 * with DATA1 (IN: at most wLength bytes, ended by a short or zero-length packet when shorter
 * than wLength; OUT: exactly wLength bytes), then a zero-length status packet the other way,
 * always DATA1. A new SETUP abandons whatever transfer was in progress.
 * Anything unsupported or malformed (unknown request, descriptor, interface, endpoint,
 * direction or length, a request for the device qualifier of this full-speed-only device,
 * remote wakeup) is answered with a STALL of endpoint 0 (the "request error" of 9.2.7); the
 * next SETUP clears it. Nothing waits: every event returns at once.
 * SET_ADDRESS takes effect after its status stage (9.4.6); SET_CONFIGURATION 0 or 1 at once:
 * the board reconfigures (or disables) the bulk endpoints when `changes` says so. A bus reset
 * returns to the default state: address 0, not configured, DTR/RTS low, default line coding. */
#ifndef MBOT_USB_DEVICE_H
#define MBOT_USB_DEVICE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "mbot_usb/descriptors.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mbot_usb_setup {
  uint8_t request_type; /* bmRequestType: bit 7 direction (1 = IN), 6:5 type, 4:0 recipient */
  uint8_t request;
  uint16_t value;
  uint16_t index;
  uint16_t length;
} mbot_usb_setup_t;

mbot_usb_setup_t mbot_usb_setup_parse(const uint8_t raw[8]);

/* CDC line coding (PSTN 1.2 table 17): 7 bytes on the wire. The firmware ignores it (USB is
 * not a UART) but stores and reports it, as hosts expect. */
typedef struct mbot_usb_line_coding {
  uint32_t baud;
  uint8_t stop_bits; /* 0: 1, 1: 1.5, 2: 2 */
  uint8_t parity;    /* 0 none, 1 odd, 2 even, 3 mark, 4 space */
  uint8_t data_bits; /* 5, 6, 7, 8 or 16 */
} mbot_usb_line_coding_t;

#define MBOT_USB_CDC_DTR 0x1u
#define MBOT_USB_CDC_RTS 0x2u

typedef struct mbot_usb_cdc {
  mbot_usb_line_coding_t coding;
  uint16_t control_lines; /* MBOT_USB_CDC_DTR | MBOT_USB_CDC_RTS as the host last set them */
  uint32_t breaks;        /* SEND_BREAK requests */
} mbot_usb_cdc_t;

typedef enum mbot_usb_ep0_state {
  MBOT_USB_EP0_IDLE = 0,
  MBOT_USB_EP0_DATA_IN,    /* sending the data stage */
  MBOT_USB_EP0_STATUS_OUT, /* waiting for the host's zero-length status packet */
  MBOT_USB_EP0_DATA_OUT,   /* receiving the data stage */
  MBOT_USB_EP0_STATUS_IN,  /* our zero-length status packet is armed */
  MBOT_USB_EP0_STALLED
} mbot_usb_ep0_state_t;

typedef enum mbot_usb_ep0_action_kind {
  MBOT_USB_EP0_NONE = 0,
  MBOT_USB_EP0_SEND,    /* arm EP0 IN with data/len (len may be 0) and pid */
  MBOT_USB_EP0_RECEIVE, /* arm EP0 OUT for up to 64 bytes with pid */
  MBOT_USB_EP0_STALL    /* stall EP0 both ways until the next SETUP */
} mbot_usb_ep0_action_kind_t;

typedef struct mbot_usb_ep0_action {
  mbot_usb_ep0_action_kind_t kind;
  const uint8_t *data;
  uint16_t len;
  uint8_t pid;
} mbot_usb_ep0_action_t;

/* Bits of mbot_usb_device_t.changes, set by the logic, cleared by the board once handled. */
#define MBOT_USB_CHANGED_CONFIGURATION 0x1u /* configured or deconfigured: (re)set endpoints */
#define MBOT_USB_CHANGED_LINES 0x2u         /* DTR/RTS of a function changed */
#define MBOT_USB_CHANGED_HALT 0x4u          /* an endpoint's halt was set or cleared */

typedef struct mbot_usb_stats {
  uint32_t setups;
  uint32_t stalled_requests; /* setups answered with STALL */
  uint32_t bus_resets;
  uint32_t suspends;
  uint32_t resumes;
  uint32_t configurations; /* SET_CONFIGURATION 1 accepted */
} mbot_usb_stats_t;

typedef struct mbot_usb_device {
  uint8_t address;
  uint8_t pending_address;
  bool address_pending;
  uint8_t configuration; /* 0: not configured */
  bool suspended;
  mbot_usb_cdc_t cdc[MBOT_USB_CDC_COUNT];
  uint32_t halted;       /* bit n: OUT endpoint n halted, bit 16 + n: IN endpoint n */
  uint32_t halt_changed; /* the same bits, for the board: which endpoints to reset */
  uint32_t changes;      /* MBOT_USB_CHANGED_* */
  mbot_usb_stats_t stats;
  /* endpoint 0 */
  mbot_usb_ep0_state_t ep0;
  mbot_usb_setup_t setup;
  const uint8_t *in_data;
  uint16_t in_left;
  bool in_zlp;
  uint8_t pid;
  uint8_t out_data[8];
  uint16_t out_len;
  uint8_t reply[8];
  uint8_t string[64];
} mbot_usb_device_t;

/* Power-on state (as after a bus reset, counters zero). */
void mbot_usb_device_init(mbot_usb_device_t *d);

void mbot_usb_on_bus_reset(mbot_usb_device_t *d);
void mbot_usb_on_suspend(mbot_usb_device_t *d);
void mbot_usb_on_resume(mbot_usb_device_t *d);

/* A SETUP packet arrived (8 bytes as read from the controller). */
mbot_usb_ep0_action_t mbot_usb_on_setup(mbot_usb_device_t *d, const uint8_t raw[8]);

/* The EP0 IN packet armed last has been sent. */
mbot_usb_ep0_action_t mbot_usb_on_ep0_in_done(mbot_usb_device_t *d);

/* The EP0 OUT buffer armed last received len bytes. */
mbot_usb_ep0_action_t mbot_usb_on_ep0_out_done(mbot_usb_device_t *d, const uint8_t *data, size_t len);

bool mbot_usb_configured(const mbot_usb_device_t *d);

/* DTR of CDC function f as the host set it (false while not configured). */
bool mbot_usb_dtr(const mbot_usb_device_t *d, unsigned f);

/* Whether endpoint ep (1..4) of the given direction is halted. */
bool mbot_usb_halted(const mbot_usb_device_t *d, unsigned ep, bool in);

#ifdef __cplusplus
}
#endif

#endif

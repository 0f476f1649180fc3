#include "mbot_usb/descriptors.h"

#define LO(x) ((uint8_t)((x)&0xFFu))
#define HI(x) ((uint8_t)(((x) >> 8) & 0xFFu))

static const uint8_t g_device[MBOT_USB_DEVICE_DESC_BYTES] = {
    MBOT_USB_DEVICE_DESC_BYTES,
    MBOT_USB_DESC_DEVICE,
    0x00,
    0x02, /* bcdUSB 2.00 */
    0xEF,
    0x02,
    0x01, /* miscellaneous / common class / interface association */
    MBOT_USB_EP0_SIZE,
    LO(MBOT_USB_VID),
    HI(MBOT_USB_VID),
    LO(MBOT_USB_PID),
    HI(MBOT_USB_PID),
    LO(MBOT_USB_BCD_DEVICE),
    HI(MBOT_USB_BCD_DEVICE),
    MBOT_USB_STR_MANUFACTURER,
    MBOT_USB_STR_PRODUCT,
    MBOT_USB_STR_SERIAL,
    1, /* bNumConfigurations */
};

/* One CDC ACM function (66 bytes): IAD, communication interface with its class-specific header,
 * call management, ACM and union descriptors and the notification endpoint, then the data
 * interface with its bulk OUT and IN endpoints. */
#define CDC_FUNCTION(f)                                                                                               \
  8, MBOT_USB_DESC_IAD, (uint8_t)(2u * (f)), 2, 0x02, 0x02, 0x00, 0, 9, MBOT_USB_DESC_INTERFACE, (uint8_t)(2u * (f)), \
      0, 1, 0x02, 0x02, 0x00, MBOT_USB_STR_CDC, 5, MBOT_USB_DESC_CS_INTERFACE, 0x00, 0x20,                            \
      0x01,                                                                /* header, CDC 1.20 */                     \
      5, MBOT_USB_DESC_CS_INTERFACE, 0x01, 0x00, (uint8_t)(2u * (f) + 1u), /* call management */                      \
      4, MBOT_USB_DESC_CS_INTERFACE, 0x02, 0x02, /* ACM: line coding + serial state requests */                       \
      5, MBOT_USB_DESC_CS_INTERFACE, 0x06, (uint8_t)(2u * (f)), (uint8_t)(2u * (f) + 1u), /* union */                 \
      7, MBOT_USB_DESC_ENDPOINT, (uint8_t)(0x80u | MBOT_USB_EP_NOTIFY(f)), 0x03, MBOT_USB_NOTIFY_SIZE, 0, 16, 9,      \
      MBOT_USB_DESC_INTERFACE, (uint8_t)(2u * (f) + 1u), 0, 2, 0x0A, 0x00, 0x00, 0, 7, MBOT_USB_DESC_ENDPOINT,        \
      (uint8_t)MBOT_USB_EP_BULK(f), 0x02, MBOT_USB_BULK_SIZE, 0, 0, 7, MBOT_USB_DESC_ENDPOINT,                        \
      (uint8_t)(0x80u | MBOT_USB_EP_BULK(f)), 0x02, MBOT_USB_BULK_SIZE, 0, 0

static const uint8_t g_config[MBOT_USB_CONFIG_DESC_BYTES] = {
    9,
    MBOT_USB_DESC_CONFIGURATION,
    LO(MBOT_USB_CONFIG_DESC_BYTES),
    HI(MBOT_USB_CONFIG_DESC_BYTES),
    MBOT_USB_INTERFACE_COUNT,
    1,    /* bConfigurationValue */
    0,    /* iConfiguration */
    0x80, /* bus powered, no remote wakeup */
    125,  /* 250 mA */
    CDC_FUNCTION(0u),
    CDC_FUNCTION(1u),
};

/* pico-sdk's defaults for the manufacturer and product; the stock serial number is the flash
 * chip's unique id, which this firmware does not read (a fixed string instead, README). */
static const char *const g_strings[MBOT_USB_STR_COUNT] = {
    [MBOT_USB_STR_MANUFACTURER] = "Raspberry Pi",
    [MBOT_USB_STR_PRODUCT] = "Pico",
    [MBOT_USB_STR_SERIAL] = "MBOTBOTLAB000001",
    [MBOT_USB_STR_CDC] = "Board CDC 2x",
};

const uint8_t *mbot_usb_device_descriptor(void) { return g_device; }
const uint8_t *mbot_usb_config_descriptor(void) { return g_config; }

const char *mbot_usb_string_text(uint8_t index) { return index < MBOT_USB_STR_COUNT ? g_strings[index] : NULL; }

size_t mbot_usb_string_descriptor(uint8_t index, uint8_t *out, size_t cap) {
  if (index == MBOT_USB_STR_LANGID) {
    if (cap < 4u) return 0u;
    out[0] = 4u;
    out[1] = MBOT_USB_DESC_STRING;
    out[2] = 0x09u; /* 0x0409 English (United States) */
    out[3] = 0x04u;
    return 4u;
  }
  const char *text = mbot_usb_string_text(index);
  if (text == NULL) return 0u;
  size_t chars = 0u;
  while (text[chars] != '\0') chars += 1u;
  const size_t len = 2u + 2u * chars;
  if (len > cap || len > 255u) return 0u;
  out[0] = (uint8_t)len;
  out[1] = MBOT_USB_DESC_STRING;
  for (size_t i = 0; i < chars; ++i) {
    out[2u + 2u * i] = (uint8_t)text[i];
    out[3u + 2u * i] = 0u;
  }
  return len;
}

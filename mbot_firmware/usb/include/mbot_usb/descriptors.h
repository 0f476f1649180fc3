/* The MBot control board's USB identity: a full-speed composite device of two CDC ACM functions,
 * enumerating as the stock MBot firmware does (pico-sdk's USB stdio with two CDC interfaces):
 *   VID:PID 2e8a:000b, class EF/02/01 (interface association), one configuration;
 *   interfaces 0 (communication) + 1 (data) = the text console   -> udev /dev/mbot_tty,
 *   interfaces 2 (communication) + 3 (data) = the serial protocol -> udev /dev/mbot_lcm;
 *   both communication interfaces carry the string "Board CDC 2x", which the MBot udev rules
 *   (mbot_sys_utils udev_rules/50-mbot.rules) match together with bInterfaceNumber 00 / 02.
 * Layouts follow USB 2.0 chapter 9.6, the IAD ECN and CDC 1.2 / PSTN 1.2 (ACM functional
 * descriptors). Endpoint numbers follow pico-sdk's single-CDC layout (notification 0x81, data
 * 0x02/0x82), the second function on the next numbers (0x83, 0x04/0x84). */
#ifndef MBOT_USB_DESCRIPTORS_H
#define MBOT_USB_DESCRIPTORS_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MBOT_USB_VID 0x2E8Au
#define MBOT_USB_PID 0x000Bu
#define MBOT_USB_BCD_DEVICE 0x0100u
#define MBOT_USB_EP0_SIZE 64u
#define MBOT_USB_BULK_SIZE 64u
#define MBOT_USB_NOTIFY_SIZE 8u

/* The two CDC functions. */
#define MBOT_USB_CDC_COUNT 2u
#define MBOT_USB_CDC_CONSOLE 0u /* interfaces 0/1 */
#define MBOT_USB_CDC_DATA 1u    /* interfaces 2/3 */
#define MBOT_USB_INTERFACE_COUNT 4u

/* Endpoint numbers of function f (0 console, 1 data): notification IN 2f+1, bulk OUT/IN 2f+2. */
#define MBOT_USB_EP_NOTIFY(f) (2u * (f) + 1u)
#define MBOT_USB_EP_BULK(f) (2u * (f) + 2u)
#define MBOT_USB_EP_COUNT 5u /* endpoint numbers 0..4 are used */

/* String indices. */
#define MBOT_USB_STR_LANGID 0u
#define MBOT_USB_STR_MANUFACTURER 1u
#define MBOT_USB_STR_PRODUCT 2u
#define MBOT_USB_STR_SERIAL 3u
#define MBOT_USB_STR_CDC 4u
#define MBOT_USB_STR_COUNT 5u

#define MBOT_USB_DEVICE_DESC_BYTES 18u
#define MBOT_USB_CONFIG_DESC_BYTES 141u /* 9 + 2 x 66 */

/* Descriptor types (USB 2.0 table 9-5) and the class codes used. */
#define MBOT_USB_DESC_DEVICE 1u
#define MBOT_USB_DESC_CONFIGURATION 2u
#define MBOT_USB_DESC_STRING 3u
#define MBOT_USB_DESC_INTERFACE 4u
#define MBOT_USB_DESC_ENDPOINT 5u
#define MBOT_USB_DESC_DEVICE_QUALIFIER 6u
#define MBOT_USB_DESC_IAD 11u
#define MBOT_USB_DESC_CS_INTERFACE 0x24u

const uint8_t *mbot_usb_device_descriptor(void);
const uint8_t *mbot_usb_config_descriptor(void);

/* The string descriptor of index (UTF-16LE, bLength/bDescriptorType header) written to out;
 * returns its length, or 0 for an index with no string or cap too small. langid is not checked
 * (one language, 0x0409, as the stock firmware). */
size_t mbot_usb_string_descriptor(uint8_t index, uint8_t *out, size_t cap);

/* The ASCII text of string index (NULL if none), for tests and documentation. */
const char *mbot_usb_string_text(uint8_t index);

#ifdef __cplusplus
}
#endif

#endif

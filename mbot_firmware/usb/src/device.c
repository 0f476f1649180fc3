#include "mbot_usb/device.h"

#include <string.h>

/* bmRequestType fields (USB 2.0 table 9-2). */
#define DIR_IN 0x80u
#define TYPE_MASK 0x60u
#define TYPE_STANDARD 0x00u
#define TYPE_CLASS 0x20u
#define RECIPIENT_MASK 0x1Fu
#define RECIPIENT_DEVICE 0u
#define RECIPIENT_INTERFACE 1u
#define RECIPIENT_ENDPOINT 2u

/* Standard requests (table 9-4) and feature selectors (table 9-6). */
#define REQ_GET_STATUS 0u
#define REQ_CLEAR_FEATURE 1u
#define REQ_SET_FEATURE 3u
#define REQ_SET_ADDRESS 5u
#define REQ_GET_DESCRIPTOR 6u
#define REQ_GET_CONFIGURATION 8u
#define REQ_SET_CONFIGURATION 9u
#define REQ_GET_INTERFACE 10u
#define REQ_SET_INTERFACE 11u
#define FEATURE_ENDPOINT_HALT 0u

/* CDC PSTN requests (PSTN 1.2 table 13). */
#define CDC_SET_LINE_CODING 0x20u
#define CDC_GET_LINE_CODING 0x21u
#define CDC_SET_CONTROL_LINE_STATE 0x22u
#define CDC_SEND_BREAK 0x23u
#define LINE_CODING_BYTES 7u

#define EP0_PACKET MBOT_USB_EP0_SIZE

mbot_usb_setup_t mbot_usb_setup_parse(const uint8_t raw[8]) {
  mbot_usb_setup_t s;
  s.request_type = raw[0];
  s.request = raw[1];
  s.value = (uint16_t)(raw[2] | (raw[3] << 8));
  s.index = (uint16_t)(raw[4] | (raw[5] << 8));
  s.length = (uint16_t)(raw[6] | (raw[7] << 8));
  return s;
}

static void line_coding_default(mbot_usb_line_coding_t *c) {
  c->baud = 115200u;
  c->stop_bits = 0u;
  c->parity = 0u;
  c->data_bits = 8u;
}

static void to_default_state(mbot_usb_device_t *d) {
  if (d->configuration != 0u) d->changes |= MBOT_USB_CHANGED_CONFIGURATION;
  for (unsigned f = 0; f < MBOT_USB_CDC_COUNT; ++f) {
    if (d->cdc[f].control_lines != 0u) d->changes |= MBOT_USB_CHANGED_LINES;
    d->cdc[f].control_lines = 0u;
    line_coding_default(&d->cdc[f].coding);
  }
  d->address = 0u;
  d->address_pending = false;
  d->configuration = 0u;
  d->halted = 0u;
  d->suspended = false;
  d->ep0 = MBOT_USB_EP0_IDLE;
}

void mbot_usb_device_init(mbot_usb_device_t *d) {
  memset(d, 0, sizeof *d);
  to_default_state(d);
  d->changes = 0u;
}

void mbot_usb_on_bus_reset(mbot_usb_device_t *d) {
  d->stats.bus_resets += 1u;
  to_default_state(d);
}

void mbot_usb_on_suspend(mbot_usb_device_t *d) {
  if (!d->suspended) d->stats.suspends += 1u;
  d->suspended = true;
}

void mbot_usb_on_resume(mbot_usb_device_t *d) {
  if (d->suspended) d->stats.resumes += 1u;
  d->suspended = false;
}

bool mbot_usb_configured(const mbot_usb_device_t *d) { return d->configuration != 0u; }

bool mbot_usb_dtr(const mbot_usb_device_t *d, unsigned f) {
  return f < MBOT_USB_CDC_COUNT && mbot_usb_configured(d) && (d->cdc[f].control_lines & MBOT_USB_CDC_DTR) != 0u;
}

static uint32_t halt_bit(unsigned ep, bool in) { return 1u << (ep + (in ? 16u : 0u)); }

bool mbot_usb_halted(const mbot_usb_device_t *d, unsigned ep, bool in) { return (d->halted & halt_bit(ep, in)) != 0u; }

/* ---- the outcome of a request ---- */

typedef enum { R_STALL, R_IN, R_OUT, R_STATUS } reply_kind_t;
typedef struct {
  reply_kind_t kind;
  const uint8_t *data;
  uint16_t len;
} reply_t;

static reply_t stall(void) { return (reply_t){R_STALL, NULL, 0u}; }
static reply_t status_only(void) { return (reply_t){R_STATUS, NULL, 0u}; }
static reply_t in_data(const uint8_t *data, uint16_t len) { return (reply_t){R_IN, data, len}; }

/* An existing endpoint of our configuration: 1/3 notification IN, 2/4 bulk OUT and IN. */
static bool endpoint_exists(unsigned ep, bool in) {
  if (ep == 0u || ep >= MBOT_USB_EP_COUNT) return ep == 0u;
  return in || (ep % 2u) == 0u;
}

static reply_t get_descriptor(mbot_usb_device_t *d, const mbot_usb_setup_t *s) {
  const uint8_t type = (uint8_t)(s->value >> 8);
  const uint8_t index = (uint8_t)(s->value & 0xFFu);
  switch (type) {
    case MBOT_USB_DESC_DEVICE:
      if (index != 0u) return stall();
      return in_data(mbot_usb_device_descriptor(), MBOT_USB_DEVICE_DESC_BYTES);
    case MBOT_USB_DESC_CONFIGURATION:
      if (index != 0u) return stall();
      return in_data(mbot_usb_config_descriptor(), MBOT_USB_CONFIG_DESC_BYTES);
    case MBOT_USB_DESC_STRING: {
      const size_t n = mbot_usb_string_descriptor(index, d->string, sizeof d->string);
      if (n == 0u) return stall();
      return in_data(d->string, (uint16_t)n);
    }
    default: return stall(); /* device qualifier, other-speed configuration, interface, ... */
  }
}

static reply_t standard_device(mbot_usb_device_t *d, const mbot_usb_setup_t *s, bool in) {
  switch (s->request) {
    case REQ_GET_STATUS:
      if (!in || s->value != 0u || s->index != 0u) return stall();
      d->reply[0] = 0u; /* bus powered, remote wakeup off */
      d->reply[1] = 0u;
      return in_data(d->reply, 2u);
    case REQ_SET_ADDRESS:
      if (in || s->value > 127u || s->index != 0u || s->length != 0u) return stall();
      d->pending_address = (uint8_t)s->value;
      d->address_pending = true;
      return status_only();
    case REQ_GET_DESCRIPTOR:
      if (!in) return stall();
      return get_descriptor(d, s);
    case REQ_GET_CONFIGURATION:
      if (!in || s->value != 0u || s->index != 0u) return stall();
      d->reply[0] = d->configuration;
      return in_data(d->reply, 1u);
    case REQ_SET_CONFIGURATION:
      if (in || s->value > 1u || s->index != 0u || s->length != 0u) return stall();
      if (s->value == 1u) d->stats.configurations += 1u;
      /* Setting a configuration, even the same one, resets its endpoints' halts and toggles
       * (9.4.7, 9.1.1.5); 0 returns to the address state, which also drops DTR. */
      d->configuration = (uint8_t)s->value;
      d->halted = 0u;
      d->changes |= MBOT_USB_CHANGED_CONFIGURATION;
      if (s->value == 0u) {
        for (unsigned f = 0; f < MBOT_USB_CDC_COUNT; ++f) {
          if (d->cdc[f].control_lines != 0u) d->changes |= MBOT_USB_CHANGED_LINES;
          d->cdc[f].control_lines = 0u;
        }
      }
      return status_only();
    default: return stall(); /* CLEAR/SET_FEATURE (remote wakeup, test mode), SET_DESCRIPTOR, ... */
  }
}

static reply_t standard_interface(mbot_usb_device_t *d, const mbot_usb_setup_t *s, bool in) {
  if (!mbot_usb_configured(d) || s->index >= MBOT_USB_INTERFACE_COUNT) return stall();
  switch (s->request) {
    case REQ_GET_STATUS:
      if (!in || s->value != 0u) return stall();
      d->reply[0] = 0u;
      d->reply[1] = 0u;
      return in_data(d->reply, 2u);
    case REQ_GET_INTERFACE:
      if (!in || s->value != 0u) return stall();
      d->reply[0] = 0u; /* only alternate setting 0 exists */
      return in_data(d->reply, 1u);
    case REQ_SET_INTERFACE:
      if (in || s->value != 0u || s->length != 0u) return stall();
      return status_only();
    default: return stall();
  }
}

static reply_t standard_endpoint(mbot_usb_device_t *d, const mbot_usb_setup_t *s, bool in) {
  const unsigned ep = s->index & 0x0Fu;
  const bool ep_in = (s->index & 0x80u) != 0u;
  if ((s->index & 0xFF70u) != 0u || !endpoint_exists(ep, ep_in)) return stall();
  if (ep != 0u && !mbot_usb_configured(d)) return stall();
  switch (s->request) {
    case REQ_GET_STATUS:
      if (!in || s->value != 0u) return stall();
      d->reply[0] = ep != 0u && mbot_usb_halted(d, ep, ep_in) ? 1u : 0u;
      d->reply[1] = 0u;
      return in_data(d->reply, 2u);
    case REQ_CLEAR_FEATURE:
    case REQ_SET_FEATURE:
      if (in || s->value != FEATURE_ENDPOINT_HALT || s->length != 0u) return stall();
      if (ep != 0u) {
        /* CLEAR_FEATURE(HALT) also resets the data toggle, halted or not (9.4.5). */
        if (s->request == REQ_SET_FEATURE) {
          d->halted |= halt_bit(ep, ep_in);
        } else {
          d->halted &= ~halt_bit(ep, ep_in);
        }
        d->halt_changed |= halt_bit(ep, ep_in);
        d->changes |= MBOT_USB_CHANGED_HALT;
      }
      return status_only();
    default: return stall();
  }
}

/* Class requests go to a function's communication interface (0 or 2). */
static reply_t cdc_class(mbot_usb_device_t *d, const mbot_usb_setup_t *s, bool in) {
  if ((s->request_type & RECIPIENT_MASK) != RECIPIENT_INTERFACE || !mbot_usb_configured(d) ||
      s->index >= MBOT_USB_INTERFACE_COUNT || (s->index % 2u) != 0u) {
    return stall();
  }
  mbot_usb_cdc_t *cdc = &d->cdc[s->index / 2u];
  switch (s->request) {
    case CDC_SET_LINE_CODING:
      if (in || s->length != LINE_CODING_BYTES || s->value != 0u) return stall();
      return (reply_t){R_OUT, NULL, LINE_CODING_BYTES};
    case CDC_GET_LINE_CODING:
      if (!in || s->value != 0u) return stall();
      d->reply[0] = (uint8_t)(cdc->coding.baud & 0xFFu);
      d->reply[1] = (uint8_t)((cdc->coding.baud >> 8) & 0xFFu);
      d->reply[2] = (uint8_t)((cdc->coding.baud >> 16) & 0xFFu);
      d->reply[3] = (uint8_t)((cdc->coding.baud >> 24) & 0xFFu);
      d->reply[4] = cdc->coding.stop_bits;
      d->reply[5] = cdc->coding.parity;
      d->reply[6] = cdc->coding.data_bits;
      return in_data(d->reply, LINE_CODING_BYTES);
    case CDC_SET_CONTROL_LINE_STATE: {
      if (in || s->length != 0u || (s->value & ~0x3u) != 0u) return stall();
      if (cdc->control_lines != s->value) d->changes |= MBOT_USB_CHANGED_LINES;
      cdc->control_lines = s->value;
      return status_only();
    }
    case CDC_SEND_BREAK:
      if (in || s->length != 0u) return stall();
      cdc->breaks += 1u;
      return status_only();
    default: return stall();
  }
}

static reply_t handle_request(mbot_usb_device_t *d, const mbot_usb_setup_t *s) {
  const bool in = (s->request_type & DIR_IN) != 0u;
  const uint8_t type = s->request_type & TYPE_MASK;
  if (type == TYPE_CLASS) return cdc_class(d, s, in);
  if (type != TYPE_STANDARD) return stall();
  switch (s->request_type & RECIPIENT_MASK) {
    case RECIPIENT_DEVICE: return standard_device(d, s, in);
    case RECIPIENT_INTERFACE: return standard_interface(d, s, in);
    case RECIPIENT_ENDPOINT: return standard_endpoint(d, s, in);
    default: return stall();
  }
}

/* SET_LINE_CODING's data stage: checked, then stored. */
static bool apply_out_data(mbot_usb_device_t *d) {
  const mbot_usb_setup_t *s = &d->setup;
  if (s->request != CDC_SET_LINE_CODING || d->out_len != LINE_CODING_BYTES) return false;
  const uint8_t *p = d->out_data;
  mbot_usb_line_coding_t c;
  c.baud = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
  c.stop_bits = p[4];
  c.parity = p[5];
  c.data_bits = p[6];
  const bool bits_ok =
      c.data_bits == 5u || c.data_bits == 6u || c.data_bits == 7u || c.data_bits == 8u || c.data_bits == 16u;
  if (c.baud == 0u || c.stop_bits > 2u || c.parity > 4u || !bits_ok) return false;
  d->cdc[s->index / 2u].coding = c;
  return true;
}

/* ---- endpoint 0 stages ---- */

static mbot_usb_ep0_action_t action(mbot_usb_ep0_action_kind_t kind, const uint8_t *data, uint16_t len, uint8_t pid) {
  mbot_usb_ep0_action_t a = {kind, data, len, pid};
  return a;
}

static mbot_usb_ep0_action_t stall_ep0(mbot_usb_device_t *d) {
  d->ep0 = MBOT_USB_EP0_STALLED;
  return action(MBOT_USB_EP0_STALL, NULL, 0u, 0u);
}

static mbot_usb_ep0_action_t status_in(mbot_usb_device_t *d) {
  d->ep0 = MBOT_USB_EP0_STATUS_IN;
  return action(MBOT_USB_EP0_SEND, NULL, 0u, 1u);
}

/* The next data-stage packet, or the status stage once the data is all sent. */
static mbot_usb_ep0_action_t next_in_packet(mbot_usb_device_t *d) {
  if (d->in_left == 0u && !d->in_zlp) {
    d->ep0 = MBOT_USB_EP0_STATUS_OUT;
    return action(MBOT_USB_EP0_RECEIVE, NULL, EP0_PACKET, 1u);
  }
  const uint16_t n = d->in_left > EP0_PACKET ? (uint16_t)EP0_PACKET : d->in_left;
  if (n == 0u) d->in_zlp = false;
  const mbot_usb_ep0_action_t a = action(MBOT_USB_EP0_SEND, d->in_data, n, d->pid);
  d->in_data += n;
  d->in_left = (uint16_t)(d->in_left - n);
  d->pid ^= 1u;
  return a;
}

mbot_usb_ep0_action_t mbot_usb_on_setup(mbot_usb_device_t *d, const uint8_t raw[8]) {
  d->stats.setups += 1u;
  d->setup = mbot_usb_setup_parse(raw);
  d->address_pending = false;
  d->out_len = 0u;
  const mbot_usb_setup_t *s = &d->setup;
  const reply_t r = handle_request(d, s);
  const bool in = (s->request_type & DIR_IN) != 0u;
  switch (r.kind) {
    case R_IN:
      if (s->length == 0u) return status_in(d); /* no data stage was asked for */
      d->in_data = r.data;
      d->in_left = r.len < s->length ? r.len : s->length;
      d->in_zlp = d->in_left < s->length && (d->in_left % EP0_PACKET) == 0u;
      d->pid = 1u;
      d->ep0 = MBOT_USB_EP0_DATA_IN;
      return next_in_packet(d);
    case R_OUT:
      d->pid = 1u;
      d->ep0 = MBOT_USB_EP0_DATA_OUT;
      return action(MBOT_USB_EP0_RECEIVE, NULL, EP0_PACKET, 1u);
    case R_STATUS:
      if (in) break; /* a host-to-device request sent as IN is malformed */
      return status_in(d);
    case R_STALL:
    default: break;
  }
  d->stats.stalled_requests += 1u;
  d->address_pending = false;
  return stall_ep0(d);
}

mbot_usb_ep0_action_t mbot_usb_on_ep0_in_done(mbot_usb_device_t *d) {
  switch (d->ep0) {
    case MBOT_USB_EP0_DATA_IN: return next_in_packet(d);
    case MBOT_USB_EP0_STATUS_IN:
      if (d->address_pending) {
        d->address = d->pending_address;
        d->address_pending = false;
      }
      d->ep0 = MBOT_USB_EP0_IDLE;
      return action(MBOT_USB_EP0_NONE, NULL, 0u, 0u);
    default: return action(MBOT_USB_EP0_NONE, NULL, 0u, 0u);
  }
}

mbot_usb_ep0_action_t mbot_usb_on_ep0_out_done(mbot_usb_device_t *d, const uint8_t *data, size_t len) {
  switch (d->ep0) {
    case MBOT_USB_EP0_STATUS_OUT: d->ep0 = MBOT_USB_EP0_IDLE; return action(MBOT_USB_EP0_NONE, NULL, 0u, 0u);
    case MBOT_USB_EP0_DATA_OUT: {
      if (d->out_len + len > sizeof d->out_data || d->out_len + len > d->setup.length) {
        d->stats.stalled_requests += 1u;
        return stall_ep0(d);
      }
      memcpy(d->out_data + d->out_len, data, len);
      d->out_len = (uint16_t)(d->out_len + len);
      if (d->out_len < d->setup.length && len == EP0_PACKET) {
        d->pid ^= 1u;
        return action(MBOT_USB_EP0_RECEIVE, NULL, EP0_PACKET, d->pid);
      }
      if (!apply_out_data(d)) {
        d->stats.stalled_requests += 1u;
        return stall_ep0(d);
      }
      return status_in(d);
    }
    default: return action(MBOT_USB_EP0_NONE, NULL, 0u, 0u);
  }
}

/* Register access for the USB device stack. The protocol decisions (which descriptor, STALL or
 * not, which buffer and PID next, when to send a zero-length packet, whether an OUT buffer may be
 * handed over) are the portable logic's (mbot_usb); this file moves bytes between the rings and
 * the DPRAM and writes the control words.
 *
 * DPRAM layout (4.1.2.5): EP0's buffer at 0x100; the notification endpoints 0x81 / 0x83 at
 * 0x180 / 0x1C0 (configured, never armed: they NAK, as the stock firmware's do); bulk endpoints
 * double-buffered, buffer 1 64 bytes after buffer 0: 0x02 at 0x200, 0x82 at 0x280, 0x04 at
 * 0x300, 0x84 at 0x380.
 * Buffer control words are written one 16-bit half at a time (the other buffer's half may be in
 * the controller's hands), first without AVAILABLE and then with it (4.1.2.5.1: the controller
 * runs on clk_usb and must see the other fields settled before AVAILABLE).
 * Suspend: SIE_STATUS.SUSPENDED is written to clear it and the DEV_SUSPEND interrupt is masked
 * until the bus resumes or resets, so a bus that stays idle (cable pulled: the RP2040 has no VBUS
 * sense here, an unplug looks like a suspend, the replug like a bus reset) cannot keep the
 * interrupt asserted. */
#include "usb.h"

#include "mbot_usb/bulk.h"
#include "mbot_usb/device.h"
#include "mbot_usb/ring.h"
#include "nvic.h"
#include "regs.h"
#include "resets.h"

#define DPRAM8(off) (*(volatile uint8_t *)(uintptr_t)(USBCTRL_DPRAM_BASE + (off)))
#define DPRAM16(addr) (*(volatile uint16_t *)(uintptr_t)(addr))

#define NOTIFY_BUF(f) (0x180u + 0x40u * (f))
#define BULK_OUT_BUF(f) (0x200u + 0x100u * (f))
#define BULK_IN_BUF(f) (0x280u + 0x100u * (f))
#define BULK_TYPE 2u
#define INTERRUPT_TYPE 3u
#define DEV_INTS \
  (USB_INT_BUFF_STATUS | USB_INT_BUS_RESET | USB_INT_SETUP_REQ | USB_INT_DEV_SUSPEND | USB_INT_DEV_RESUME_FROM_HOST)

typedef struct usb_function {
  mbot_ring_t tx;
  mbot_ring_t rx;
  mbot_usb_bulk_t in;
  mbot_usb_bulk_t out;
  bool throttled;
} usb_function_t;

static mbot_usb_device_t g_dev;
static usb_function_t g_fn[MBOT_USB_CDC_COUNT];
static uint8_t g_data_tx[USB_DATA_TX_RING_BYTES];
static uint8_t g_data_rx[USB_DATA_RX_RING_BYTES];
static uint8_t g_console_tx[USB_CONSOLE_TX_RING_BYTES];
static uint8_t g_console_rx[USB_CONSOLE_RX_RING_BYTES];
static volatile uint32_t g_data_tx_no_host;
static volatile uint32_t g_rx_throttled;
static bool g_enabled;
static bool g_data_dtr;
static volatile uint32_t g_data_opens;

/* ---- DPRAM copies (32-bit accesses; buffers are 64-byte aligned) ---- */

static void dpram_write(uint32_t off, const uint8_t *src, size_t n) {
  for (size_t i = 0; i < n; i += 4u) {
    uint32_t w = 0u;
    for (size_t k = 0; k < 4u && i + k < n; ++k) w |= (uint32_t)src[i + k] << (8u * k);
    REG32(USBCTRL_DPRAM_BASE + off + i) = w;
  }
}

static void dpram_read(uint32_t off, uint8_t *dst, size_t n) {
  for (size_t i = 0; i < n; i += 4u) {
    const uint32_t w = REG32(USBCTRL_DPRAM_BASE + off + i);
    for (size_t k = 0; k < 4u && i + k < n; ++k) dst[i + k] = (uint8_t)(w >> (8u * k));
  }
}

/* Hands buffer half `buffer` (0 or 1) of the control word at ctrl_addr to the controller. */
static void buffer_arm(uint32_t ctrl_addr, uint8_t buffer, uint16_t fields) {
  const uint32_t half = ctrl_addr + 2u * buffer;
  DPRAM16(half) = fields;
  __asm__ volatile("nop\n\tnop\n\tnop" ::: "memory"); /* > 1 clk_usb cycle at 125/48 MHz */
  DPRAM16(half) = (uint16_t)(fields | USB_BUF_CTRL_AVAILABLE);
}

static uint8_t available_bits(uint32_t ctrl) {
  return (uint8_t)(((ctrl & USB_BUF_CTRL_AVAILABLE) != 0u ? 1u : 0u) |
                   ((ctrl & (USB_BUF_CTRL_AVAILABLE << 16)) != 0u ? 2u : 0u));
}

/* ---- endpoint 0 ---- */

static void ep0_do(mbot_usb_ep0_action_t a) {
  const uint16_t pid = a.pid != 0u ? (uint16_t)USB_BUF_CTRL_DATA1_PID : 0u;
  switch (a.kind) {
    case MBOT_USB_EP0_SEND:
      if (a.len > 0u) dpram_write(USB_DPRAM_EP0_BUF, a.data, a.len);
      buffer_arm(USB_DPRAM_EP_IN_BUF_CTRL(0u), 0u, (uint16_t)(USB_BUF_CTRL_FULL | pid | a.len));
      break;
    case MBOT_USB_EP0_RECEIVE: buffer_arm(USB_DPRAM_EP_OUT_BUF_CTRL(0u), 0u, (uint16_t)(pid | a.len)); break;
    case MBOT_USB_EP0_STALL:
      REG32(USB_EP_STALL_ARM) = USB_EP_STALL_ARM_EP0_IN | USB_EP_STALL_ARM_EP0_OUT;
      REG32(USB_DPRAM_EP_IN_BUF_CTRL(0u)) = USB_BUF_CTRL_STALL;
      REG32(USB_DPRAM_EP_OUT_BUF_CTRL(0u)) = USB_BUF_CTRL_STALL;
      break;
    case MBOT_USB_EP0_NONE:
    default: break;
  }
}

/* ---- bulk endpoints ---- */

static void service_in(unsigned f) {
  usb_function_t *fn = &g_fn[f];
  const unsigned ep = MBOT_USB_EP_BULK(f);
  if (!mbot_usb_configured(&g_dev) || mbot_usb_halted(&g_dev, ep, true)) return;
  const uint32_t ctrl_addr = USB_DPRAM_EP_IN_BUF_CTRL(ep);
  while (mbot_usb_bulk_take_done(&fn->in, available_bits(REG32(ctrl_addr))) >= 0) {}
  uint16_t len = 0u;
  while (mbot_usb_bulk_in_plan(&fn->in, mbot_ring_used(&fn->tx), MBOT_USB_BULK_SIZE, &len)) {
    uint8_t buffer = 0u;
    uint8_t pid = 0u;
    (void)mbot_usb_bulk_arm(&fn->in, len, &buffer, &pid);
    uint8_t packet[MBOT_USB_BULK_SIZE];
    const size_t n = mbot_ring_read(&fn->tx, packet, len);
    dpram_write(BULK_IN_BUF(f) + 64u * buffer, packet, n);
    buffer_arm(ctrl_addr, buffer, (uint16_t)(USB_BUF_CTRL_FULL | (pid != 0u ? USB_BUF_CTRL_DATA1_PID : 0u) | n));
  }
}

static void service_out(unsigned f) {
  usb_function_t *fn = &g_fn[f];
  const unsigned ep = MBOT_USB_EP_BULK(f);
  if (!mbot_usb_configured(&g_dev) || mbot_usb_halted(&g_dev, ep, false)) return;
  const uint32_t ctrl_addr = USB_DPRAM_EP_OUT_BUF_CTRL(ep);
  for (;;) {
    const uint32_t ctrl = REG32(ctrl_addr);
    const int done = mbot_usb_bulk_take_done(&fn->out, available_bits(ctrl));
    if (done < 0) break;
    const uint32_t len = (ctrl >> (16u * (uint32_t)done)) & USB_BUF_CTRL_LEN_MASK;
    uint8_t packet[MBOT_USB_BULK_SIZE];
    const size_t n = len > MBOT_USB_BULK_SIZE ? MBOT_USB_BULK_SIZE : len;
    dpram_read(BULK_OUT_BUF(f) + 64u * (uint32_t)done, packet, n);
    (void)mbot_ring_write(&fn->rx, packet, n); /* fits by construction; counted if not */
  }
  if (f == MBOT_USB_CDC_CONSOLE) mbot_ring_clear(&fn->rx); /* the console takes no input */
  while (mbot_usb_bulk_out_may_arm(&fn->out, mbot_ring_free(&fn->rx), MBOT_USB_BULK_SIZE)) {
    uint8_t buffer = 0u;
    uint8_t pid = 0u;
    (void)mbot_usb_bulk_arm(&fn->out, MBOT_USB_BULK_SIZE, &buffer, &pid);
    buffer_arm(ctrl_addr, buffer, (uint16_t)((pid != 0u ? USB_BUF_CTRL_DATA1_PID : 0u) | MBOT_USB_BULK_SIZE));
    fn->throttled = false;
  }
  if (mbot_usb_bulk_can_arm(&fn->out) && fn->out.armed == 0u && !fn->throttled) {
    fn->throttled = true; /* nothing armed: the host is NAKed until the loop reads */
    g_rx_throttled += 1u;
  }
}

static void endpoint_reset(unsigned ep, bool in) {
  const uint32_t ctrl_addr = in ? USB_DPRAM_EP_IN_BUF_CTRL(ep) : USB_DPRAM_EP_OUT_BUF_CTRL(ep);
  REG32(ctrl_addr) = USB_BUF_CTRL_RESET; /* buffer selector back to buffer 0 */
  REG32(ctrl_addr) = mbot_usb_halted(&g_dev, ep, in) ? USB_BUF_CTRL_STALL : 0u;
}

static void configure_endpoints(bool on) {
  for (unsigned f = 0; f < MBOT_USB_CDC_COUNT; ++f) {
    const unsigned notify = MBOT_USB_EP_NOTIFY(f);
    const unsigned bulk = MBOT_USB_EP_BULK(f);
    const uint32_t common = on ? USB_EP_CTRL_ENABLE | USB_EP_CTRL_INTERRUPT_PER_BUFF : 0u;
    const uint32_t dbl = on ? USB_EP_CTRL_DOUBLE_BUFFERED : 0u;
    REG32(USB_DPRAM_EP_IN_CTRL(notify)) = on ? common | (INTERRUPT_TYPE << USB_EP_CTRL_TYPE_LSB) | NOTIFY_BUF(f) : 0u;
    REG32(USB_DPRAM_EP_OUT_CTRL(bulk)) = on ? common | dbl | (BULK_TYPE << USB_EP_CTRL_TYPE_LSB) | BULK_OUT_BUF(f) : 0u;
    REG32(USB_DPRAM_EP_IN_CTRL(bulk)) = on ? common | dbl | (BULK_TYPE << USB_EP_CTRL_TYPE_LSB) | BULK_IN_BUF(f) : 0u;
    REG32(USB_DPRAM_EP_IN_BUF_CTRL(notify)) = 0u;
    endpoint_reset(bulk, true);
    endpoint_reset(bulk, false);
    mbot_usb_bulk_reset(&g_fn[f].in, 2u);
    mbot_usb_bulk_reset(&g_fn[f].out, 2u);
    g_fn[f].throttled = false;
  }
  /* Telemetry queued for another host or configuration is stale; console text is kept. */
  mbot_ring_clear(&g_fn[MBOT_USB_CDC_DATA].tx);
}

static void apply_changes(void) {
  if ((g_dev.changes & MBOT_USB_CHANGED_CONFIGURATION) != 0u) {
    configure_endpoints(mbot_usb_configured(&g_dev));
  } else if ((g_dev.changes & MBOT_USB_CHANGED_HALT) != 0u) {
    for (unsigned f = 0; f < MBOT_USB_CDC_COUNT; ++f) {
      const unsigned ep = MBOT_USB_EP_BULK(f);
      if ((g_dev.halt_changed & (1u << (ep + 16u))) != 0u) {
        endpoint_reset(ep, true);
        mbot_usb_bulk_reset(&g_fn[f].in, 2u);
      }
      if ((g_dev.halt_changed & (1u << ep)) != 0u) {
        endpoint_reset(ep, false);
        mbot_usb_bulk_reset(&g_fn[f].out, 2u);
      }
    }
  }
  const bool dtr = mbot_usb_dtr(&g_dev, MBOT_USB_CDC_DATA);
  if (dtr && !g_data_dtr) g_data_opens += 1u;
  if (!dtr && g_data_dtr) mbot_ring_clear(&g_fn[MBOT_USB_CDC_DATA].tx); /* the host closed it */
  g_data_dtr = dtr;
  g_dev.changes = 0u;
  g_dev.halt_changed = 0u;
  for (unsigned f = 0; f < MBOT_USB_CDC_COUNT; ++f) {
    service_out(f);
    service_in(f);
  }
}

/* ---- the interrupt ---- */

static void on_bus_reset(void) {
  REG32(USB_SIE_STATUS) = USB_SIE_STATUS_BUS_RESET;
  REG32(USB_ADDR_ENDP) = 0u;
  REG32(USB_EP_STALL_ARM) = 0u;
  REG32(USB_DPRAM_EP_IN_BUF_CTRL(0u)) = 0u;
  REG32(USB_DPRAM_EP_OUT_BUF_CTRL(0u)) = 0u;
  mbot_usb_on_bus_reset(&g_dev);
  configure_endpoints(false);
  for (unsigned f = 0; f < MBOT_USB_CDC_COUNT; ++f) mbot_ring_clear(&g_fn[f].rx);
  REG32(USB_BUFF_STATUS) = 0xFFFFFFFFu;
  REG32_SET(USB_INTE) = USB_INT_DEV_SUSPEND;
}

static void on_buffers(uint32_t done) {
  REG32(USB_BUFF_STATUS) = done; /* write 1 to clear */
  if ((done & 0x1u) != 0u) {
    const mbot_usb_ep0_action_t a = mbot_usb_on_ep0_in_done(&g_dev);
    REG32(USB_ADDR_ENDP) = g_dev.address;
    ep0_do(a);
  }
  if ((done & 0x2u) != 0u) {
    const uint32_t len = REG32(USB_DPRAM_EP_OUT_BUF_CTRL(0u)) & USB_BUF_CTRL_LEN_MASK;
    uint8_t packet[MBOT_USB_EP0_SIZE];
    const size_t n = len > MBOT_USB_EP0_SIZE ? MBOT_USB_EP0_SIZE : len;
    dpram_read(USB_DPRAM_EP0_BUF, packet, n);
    ep0_do(mbot_usb_on_ep0_out_done(&g_dev, packet, n));
  }
}

static void on_setup(void) {
  REG32(USB_SIE_STATUS) = USB_SIE_STATUS_SETUP_REC;
  REG32(USB_DPRAM_EP_IN_BUF_CTRL(0u)) = 0u; /* a SETUP abandons the transfer in progress */
  REG32(USB_DPRAM_EP_OUT_BUF_CTRL(0u)) = 0u;
  REG32(USB_EP_STALL_ARM) = 0u;
  uint8_t raw[8];
  dpram_read(0u, raw, sizeof raw);
  ep0_do(mbot_usb_on_setup(&g_dev, raw));
}

void isr_usbctrl(void);
void isr_usbctrl(void) {
  const uint32_t ints = REG32(USB_INTS);
  if ((ints & USB_INT_BUS_RESET) != 0u) on_bus_reset();
  if ((ints & USB_INT_BUFF_STATUS) != 0u) on_buffers(REG32(USB_BUFF_STATUS));
  if ((ints & USB_INT_SETUP_REQ) != 0u) on_setup();
  if ((ints & USB_INT_DEV_SUSPEND) != 0u) {
    REG32(USB_SIE_STATUS) = USB_SIE_STATUS_SUSPENDED;
    REG32_CLR(USB_INTE) = USB_INT_DEV_SUSPEND;
    mbot_usb_on_suspend(&g_dev);
  }
  if ((ints & USB_INT_DEV_RESUME_FROM_HOST) != 0u) {
    REG32(USB_SIE_STATUS) = USB_SIE_STATUS_RESUME;
    REG32_SET(USB_INTE) = USB_INT_DEV_SUSPEND;
    mbot_usb_on_resume(&g_dev);
  }
  apply_changes();
}

/* ---- API ---- */

void usb_init(void) {
  resets_cycle(RESET_USBCTRL);
  for (uint32_t off = 0u; off < USB_DPRAM_BYTES; off += 4u) REG32(USBCTRL_DPRAM_BASE + off) = 0u;
  mbot_usb_device_init(&g_dev);
  (void)mbot_ring_init(&g_fn[MBOT_USB_CDC_DATA].tx, g_data_tx, USB_DATA_TX_RING_BYTES);
  (void)mbot_ring_init(&g_fn[MBOT_USB_CDC_DATA].rx, g_data_rx, USB_DATA_RX_RING_BYTES);
  (void)mbot_ring_init(&g_fn[MBOT_USB_CDC_CONSOLE].tx, g_console_tx, USB_CONSOLE_TX_RING_BYTES);
  (void)mbot_ring_init(&g_fn[MBOT_USB_CDC_CONSOLE].rx, g_console_rx, USB_CONSOLE_RX_RING_BYTES);
  for (unsigned f = 0; f < MBOT_USB_CDC_COUNT; ++f) {
    mbot_usb_bulk_reset(&g_fn[f].in, 2u);
    mbot_usb_bulk_reset(&g_fn[f].out, 2u);
  }
  REG32(USB_MUXING) = USB_MUXING_TO_PHY | USB_MUXING_SOFTCON;
  /* No VBUS sense pin on the RP2040: VBUS is declared present (the board is powered). */
  REG32(USB_PWR) = USB_PWR_VBUS_DETECT | USB_PWR_VBUS_DETECT_OVERRIDE_EN;
  REG32(USB_MAIN_CTRL) = USB_MAIN_CTRL_CONTROLLER_EN;
  REG32(USB_SIE_CTRL) = USB_SIE_CTRL_EP0_INT_1BUF;
  REG32(USB_INTE) = DEV_INTS;
  g_enabled = true;
  nvic_enable(IRQ_USBCTRL, 2u);
  REG32_SET(USB_SIE_CTRL) = USB_SIE_CTRL_PULLUP_EN; /* attach: the host sees a full-speed device */
}

bool usb_data_write(const uint8_t *bytes, size_t n) {
  if (!g_enabled) return false;
  const uint32_t primask = irq_save();
  bool ok = false;
  if (!mbot_usb_dtr(&g_dev, MBOT_USB_CDC_DATA)) {
    g_data_tx_no_host += 1u;
  } else {
    ok = mbot_ring_write(&g_fn[MBOT_USB_CDC_DATA].tx, bytes, n);
    service_in(MBOT_USB_CDC_DATA);
  }
  irq_restore(primask);
  return ok;
}

size_t usb_data_read(uint8_t *out, size_t cap) {
  if (!g_enabled) return 0u;
  const size_t n = mbot_ring_read(&g_fn[MBOT_USB_CDC_DATA].rx, out, cap);
  if (g_fn[MBOT_USB_CDC_DATA].out.armed < 2u) {
    const uint32_t primask = irq_save();
    service_out(MBOT_USB_CDC_DATA);
    irq_restore(primask);
  }
  return n;
}

bool usb_data_rx_pending(void) { return g_enabled && mbot_ring_used(&g_fn[MBOT_USB_CDC_DATA].rx) > 0u; }

bool usb_console_write(const char *text, size_t n) {
  if (!g_enabled) return false;
  const uint32_t primask = irq_save();
  const bool ok = mbot_ring_write(&g_fn[MBOT_USB_CDC_CONSOLE].tx, (const uint8_t *)text, n);
  service_in(MBOT_USB_CDC_CONSOLE);
  irq_restore(primask);
  return ok;
}

usb_stats_t usb_stats(void) {
  usb_stats_t s;
  s.setups = g_dev.stats.setups;
  s.stalled_requests = g_dev.stats.stalled_requests;
  s.bus_resets = g_dev.stats.bus_resets;
  s.suspends = g_dev.stats.suspends;
  s.resumes = g_dev.stats.resumes;
  s.configurations = g_dev.stats.configurations;
  s.data_tx_no_host = g_data_tx_no_host;
  s.data_tx_full = g_fn[MBOT_USB_CDC_DATA].tx.refused_writes;
  s.console_tx_full = g_fn[MBOT_USB_CDC_CONSOLE].tx.refused_writes;
  s.data_rx_throttled = g_rx_throttled;
  s.data_rx_lost = g_fn[MBOT_USB_CDC_DATA].rx.refused_bytes;
  s.configured = mbot_usb_configured(&g_dev);
  s.suspended = g_dev.suspended;
  s.data_dtr = mbot_usb_dtr(&g_dev, MBOT_USB_CDC_DATA);
  s.data_opens = g_data_opens;
  return s;
}

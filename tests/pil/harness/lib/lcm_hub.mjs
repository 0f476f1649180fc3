// An LCM "tcpq" hub for the full-stack scenario, in the harness process, listening on 127.0.0.1
// only (an ephemeral port): LCM's own hub (`java -cp lcm.jar lcm.lcm.TCPService PORT`) listens
// on every interface, and tests send nothing beyond loopback.
//
// The protocol, from LCM 1.3's lcm_tcpq.c (all integers 32-bit big-endian):
//   handshake: client sends MAGIC_CLIENT, version; the hub answers MAGIC_SERVER, version;
//   client -> hub: SUBSCRIBE or UNSUBSCRIBE, channel length, channel (a regular expression that
//     must match whole channel names); PUBLISH, channel length, channel, data length, data;
//   hub -> client: PUBLISH, channel length, channel, data length, data, for every published
//     message whose channel matches one of the client's subscriptions (the publisher included,
//     as on any LCM).
// Socket errors (a client's connection reset, say) are logged with the client and what it had
// published, and kept in `errors`: a reset discards what the client still had queued, so a
// scenario that counts messages must know.
import net from 'node:net';

const MAGIC_SERVER = 0x287617fa;
const MAGIC_CLIENT = 0x287617fb;
const PROTOCOL_VERSION = 0x0100;
const PUBLISH = 1;
const SUBSCRIBE = 2;
const UNSUBSCRIBE = 3;
const MAX_FIELD_BYTES = 1 << 24;

class HubClient {
  constructor(hub, socket, id) {
    this.hub = hub;
    this.socket = socket;
    this.name = `client ${id} (port ${socket.remotePort})`;
    this.buf = Buffer.alloc(0);
    this.greeted = false;
    this.subscriptions = new Map(); // channel pattern -> RegExp
    this.published = 0;
    socket.on('data', (chunk) => this.#receive(chunk));
    socket.on('error', (error) => {
      const line = `${this.name}: ${error.code ?? error.message} after ${this.published} messages published` +
        (this.buf.length > 0 ? ` (${this.buf.length} bytes of an incomplete message dropped)` : '');
      hub.errors.push(line);
      console.log(`lcm hub: ${line}`);
      socket.destroy();
    });
    socket.on('close', () => hub.clients.delete(this));
  }

  wants(channel) {
    for (const re of this.subscriptions.values()) if (re.test(channel)) return true;
    return false;
  }

  #receive(chunk) {
    this.buf = Buffer.concat([this.buf, chunk]);
    for (;;) {
      const used = this.greeted ? this.#message() : this.#greeting();
      if (used === 0) return;
      if (used < 0) {
        this.socket.destroy();
        return;
      }
      this.buf = this.buf.subarray(used);
    }
  }

  #greeting() {
    if (this.buf.length < 8) return 0;
    if (this.buf.readUInt32BE(0) !== MAGIC_CLIENT) return this.#bad('not an LCM tcpq client greeting');
    const reply = Buffer.alloc(8);
    reply.writeUInt32BE(MAGIC_SERVER, 0);
    reply.writeUInt32BE(PROTOCOL_VERSION, 4);
    this.socket.write(reply);
    this.greeted = true;
    return 8;
  }

  // Bytes used by the complete message at the start of the buffer, 0 if incomplete, -1 if bad.
  #message() {
    const b = this.buf;
    if (b.length < 8) return 0;
    const type = b.readUInt32BE(0);
    const channelLen = b.readUInt32BE(4);
    if (channelLen > MAX_FIELD_BYTES) return this.#bad(`channel length ${channelLen}`);
    if (b.length < 8 + channelLen) return 0;
    const channel = b.toString('latin1', 8, 8 + channelLen);
    if (type === SUBSCRIBE || type === UNSUBSCRIBE) {
      if (type === SUBSCRIBE) this.subscriptions.set(channel, new RegExp(`^(?:${channel})$`));
      else this.subscriptions.delete(channel);
      return 8 + channelLen;
    }
    if (type !== PUBLISH) return this.#bad(`message type ${type}`);
    if (b.length < 12 + channelLen) return 0;
    const dataLen = b.readUInt32BE(8 + channelLen);
    if (dataLen > MAX_FIELD_BYTES) return this.#bad(`data length ${dataLen} on ${channel}`);
    const total = 12 + channelLen + dataLen;
    if (b.length < total) return 0;
    this.published++;
    this.hub.publish(channel, b.subarray(0, total));
    return total;
  }

  // A protocol violation: logged and kept like a socket error; the connection is dropped.
  #bad(what) {
    const line = `${this.name}: protocol error (${what}), connection dropped`;
    this.hub.errors.push(line);
    console.log(`lcm hub: ${line}`);
    return -1;
  }
}

export class LcmTcpHub {
  /** Starts listening on 127.0.0.1 at an ephemeral port. */
  static async start() {
    const hub = new LcmTcpHub();
    await new Promise((resolve, reject) => {
      hub.server.once('error', reject);
      hub.server.listen(0, '127.0.0.1', resolve);
    });
    return hub;
  }

  constructor() {
    this.clients = new Set();
    this.published = new Map(); // channel -> messages published
    this.errors = [];           // one line per socket or protocol error, in order
    let connections = 0;
    this.server = net.createServer((socket) => {
      socket.setNoDelay(true);
      this.clients.add(new HubClient(this, socket, ++connections));
    });
  }

  get url() { return `tcpq://127.0.0.1:${this.server.address().port}`; }

  /** Forwards one PUBLISH message (already in wire form) to every subscribed client. */
  publish(channel, wire) {
    this.published.set(channel, (this.published.get(channel) ?? 0) + 1);
    // A client that has ended its side (it is leaving) is sent nothing more.
    for (const client of this.clients) if (client.socket.writable && client.wants(channel)) client.socket.write(wire);
  }

  close() {
    for (const client of this.clients) client.socket.destroy();
    this.server.close();
  }
}

// Connects to botlab-foxglove with Foxglove's own WebSocket protocol client
// (@foxglove/ws-protocol), subscribes to every advertised channel and checks what arrives.
// Before that, misbehaving clients: one that sends garbage and then drops the connection, one
// that drops it in the middle of a frame; the server must go on serving.
//
// usage: node ws_client_check.mjs URL --expect TOPIC=SCHEMA[,...] [--min N] [--seconds S]
//        [--goal X,Y --goal-topic GOAL --path-topic CONTROLLER_PATH]
// Prints one JSON summary line; exit 0 when every expected topic brought at least N messages
// with that schema (and, with --goal, a path arrived after the goal was sent), 1 otherwise.
import net from 'node:net';
import wsProtocol from '@foxglove/ws-protocol';
import WebSocket from 'ws';

const { FoxgloveClient } = wsProtocol;
// The protocol's subprotocol name as @foxglove/ws-protocol documents it, and the name Foxglove's
// SDK (0.30) negotiates for the same protocol; a server picks the one it speaks.
const SUBPROTOCOLS = [FoxgloveClient.SUPPORTED_SUBPROTOCOL, 'foxglove.sdk.v1'];

const args = process.argv.slice(2);
const url = args[0];
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const expected = new Map((opt('--expect', '') || '').split(',').filter(Boolean).map((s) => s.split('=')));
const minimum = Number(opt('--min', '1'));
const seconds = Number(opt('--seconds', '20'));
const goal = opt('--goal', null);
const goalTopic = opt('--goal-topic', 'GOAL');
const pathTopic = opt('--path-topic', 'CONTROLLER_PATH');

function sleep(ms) { return new Promise((r) => setTimeout(r, ms)); }

// A client that speaks garbage: a proper WebSocket upgrade, then text that is not the protocol,
// a binary frame with an unknown opcode, then a reset.
async function garbageClient() {
  await new Promise((resolve) => {
    const ws = new WebSocket(url, SUBPROTOCOLS);
    ws.on('open', () => {
      ws.send('{"op": "subscribe", "subscriptions": "not a list"');
      ws.send('not json at all');
      ws.send(Buffer.from([0x7f, 0x01, 0x02, 0x03]));
      setTimeout(() => { ws.terminate(); resolve(); }, 100);
    });
    ws.on('error', () => resolve());
  });
  // A connection that stops in the middle of its upgrade request, then one in the middle of a
  // WebSocket frame.
  const { hostname, port } = new URL(url);
  await new Promise((resolve) => {
    const s = net.connect(Number(port), hostname, () => {
      s.write('GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nSec-WebSocket-Pro');
      setTimeout(() => { s.destroy(); resolve(); }, 100);
    });
    s.on('error', () => resolve());
  });
  await new Promise((resolve) => {
    const ws = new WebSocket(url, SUBPROTOCOLS);
    ws.on('open', () => {
      const sock = ws._socket;  // write half a masked frame by hand, then cut the connection
      sock.write(Buffer.from([0x82, 0xfe, 0x10, 0x00, 1, 2, 3, 4, 9, 9, 9]));
      setTimeout(() => { sock.destroy(); resolve(); }, 100);
    });
    ws.on('error', () => resolve());
  });
}

async function main() {
  await garbageClient();
  const topics = new Map();  // topic -> { schemaName, encoding, count }
  const bySubscription = new Map();
  let goalSentAt = null;
  let pathsAfterGoal = 0;
  let firstJson = {};
  const client = new FoxgloveClient({ ws: new WebSocket(url, SUBPROTOCOLS) });
  let serverInfo = null;
  let closed = false;
  client.on('serverInfo', (info) => { serverInfo = info; });
  client.on('close', () => { closed = true; });
  client.on('error', (e) => { console.error(`client error: ${e.message ?? e}`); });
  client.on('advertise', (channels) => {
    for (const c of channels) {
      if (!topics.has(c.topic)) topics.set(c.topic, { schemaName: c.schemaName, encoding: c.encoding, schemas: [], count: 0 });
      topics.get(c.topic).schemas.push(c.schemaName);
      bySubscription.set(client.subscribe(c.id), c);
    }
  });
  client.on('message', ({ subscriptionId, data }) => {
    const c = bySubscription.get(subscriptionId);
    if (!c) return;
    const t = topics.get(c.topic);
    t.count += 1;
    if (c.encoding === 'json' && !(c.topic in firstJson)) {
      firstJson[c.topic] = JSON.parse(Buffer.from(data.buffer, data.byteOffset, data.byteLength).toString('utf8'));
    }
    if (goalSentAt !== null && c.topic === pathTopic) pathsAfterGoal += 1;
  });
  const enough = () => [...expected.keys()].every((topic) => (topics.get(topic)?.count ?? 0) >= minimum);
  const start = Date.now();
  while (Date.now() - start < seconds * 1000 && !closed) {
    await sleep(100);
    if (goal && goalSentAt === null && (topics.get('SLAM_MAP')?.count ?? 0) > 0 && (topics.get('SLAM_POSE')?.count ?? 0) > 0) {
      const [x, y] = goal.split(',').map(Number);
      const id = client.advertise({ topic: goalTopic, encoding: 'json', schemaName: 'foxglove.PoseInFrame' });
      await sleep(200);
      client.sendMessage(id, new TextEncoder().encode('{"garbage": '));  // a broken goal: ignored
      const pose = { timestamp: { sec: 0, nsec: 0 }, frame_id: 'map',
                     pose: { position: { x, y, z: 0 }, orientation: { x: 0, y: 0, z: 0, w: 1 } } };
      client.sendMessage(id, new TextEncoder().encode(JSON.stringify(pose)));
      goalSentAt = Date.now();
    }
    if (enough() && (!goal || pathsAfterGoal > 0)) break;
  }
  client.close();
  const problems = [];
  if (!serverInfo) problems.push('no serverInfo');
  for (const [topic, schema] of expected) {
    const t = topics.get(topic);
    if (!t) problems.push(`${topic} never advertised`);
    else if (!t.schemas.includes(schema)) problems.push(`${topic} advertised as ${t.schemas.join('/')}, expected ${schema}`);
    else if (t.count < minimum) problems.push(`${topic}: ${t.count} messages, expected at least ${minimum}`);
  }
  if (goal && pathsAfterGoal === 0) problems.push(`no ${pathTopic} after the goal`);
  console.log(JSON.stringify({
    server: serverInfo?.name ?? null,
    topics: Object.fromEntries([...topics].map(([k, v]) => [k, { schemas: v.schemas, encoding: v.encoding, count: v.count }])),
    exploration_status: firstJson.EXPLORATION_STATUS ?? null,
    paths_after_goal: pathsAfterGoal,
    problems,
  }));
  process.exit(problems.length ? 1 : 0);
}

main().catch((e) => { console.error(e); process.exit(1); });

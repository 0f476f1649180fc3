// USB descriptors as a host reads them (USB 2.0 9.6, IAD ECN, CDC 1.2), and the identity the
// stock MBot firmware enumerates with (pico-sdk USB stdio with two CDC interfaces; the MBot udev
// rules, mbot_sys_utils udev_rules/50-mbot.rules, match VID:PID 2e8a:000b, bInterfaceNumber 00
// and 02 and the interface string "Board CDC 2x").
export const STOCK = Object.freeze({
  vid: 0x2e8a, pid: 0x000b, interfaceString: 'Board CDC 2x', manufacturer: 'Raspberry Pi', product: 'Pico',
});

export function parseDevice(d) {
  const u16 = (i) => d[i] | (d[i + 1] << 8);
  return {
    bLength: d[0], bDescriptorType: d[1], bcdUSB: u16(2), bDeviceClass: d[4], bDeviceSubClass: d[5],
    bDeviceProtocol: d[6], bMaxPacketSize0: d[7], idVendor: u16(8), idProduct: u16(10), bcdDevice: u16(12),
    iManufacturer: d[14], iProduct: d[15], iSerialNumber: d[16], bNumConfigurations: d[17],
  };
}

export function parseConfig(c) {
  const out = { wTotalLength: c[2] | (c[3] << 8), bNumInterfaces: c[4], bConfigurationValue: c[5], bmAttributes: c[7],
    bMaxPower: c[8], iads: [], interfaces: [], endpoints: [], unions: [], callManagement: [], errors: [] };
  let itf = null;
  for (let i = c[0]; i < c.length;) {
    const len = c[i];
    if (len < 2 || i + len > c.length) { out.errors.push(`bad descriptor length ${len} at ${i}`); break; }
    const t = c[i + 1];
    if (t === 11) out.iads.push({ first: c[i + 2], count: c[i + 3], cls: c[i + 4], sub: c[i + 5], proto: c[i + 6] });
    else if (t === 4) {
      itf = { number: c[i + 2], alt: c[i + 3], numEndpoints: c[i + 4], cls: c[i + 5], sub: c[i + 6], proto: c[i + 7], iInterface: c[i + 8] };
      out.interfaces.push(itf);
    } else if (t === 5) out.endpoints.push({ itf: itf?.number, address: c[i + 2], attributes: c[i + 3], maxPacket: c[i + 4] | (c[i + 5] << 8), interval: c[i + 6] });
    else if (t === 0x24 && c[i + 2] === 0x06) out.unions.push({ master: c[i + 3], slave: c[i + 4] });
    else if (t === 0x24 && c[i + 2] === 0x01) out.callManagement.push({ dataInterface: c[i + 4] });
    i += len;
  }
  return out;
}

export function stringOf(d) {
  let s = '';
  for (let i = 2; i + 1 < d[0] && i + 1 < d.length; i += 2) s += String.fromCharCode(d[i] | (d[i + 1] << 8));
  return s;
}

/** Every field the host's drivers and the MBot udev rules look at, against the stock identity;
 *  returns the list of mismatches (empty: enumerates as the stock firmware does). */
export function stockMismatches(device, config, strings) {
  const bad = [];
  const expect = (what, got, want) => { if (got !== want) bad.push(`${what}: ${got} (expected ${want})`); };
  expect('device bLength', device.bLength, 18);
  expect('bcdUSB', device.bcdUSB, 0x0200);
  expect('device class (IAD composite)', `${device.bDeviceClass}/${device.bDeviceSubClass}/${device.bDeviceProtocol}`, '239/2/1');
  expect('bMaxPacketSize0', device.bMaxPacketSize0, 64);
  expect('idVendor', device.idVendor, STOCK.vid);
  expect('idProduct', device.idProduct, STOCK.pid);
  expect('bNumConfigurations', device.bNumConfigurations, 1);
  expect('manufacturer', strings[device.iManufacturer], STOCK.manufacturer);
  expect('product', strings[device.iProduct], STOCK.product);
  expect('wTotalLength', config.wTotalLength, 141);
  expect('bNumInterfaces', config.bNumInterfaces, 4);
  expect('bConfigurationValue', config.bConfigurationValue, 1);
  expect('descriptor errors', config.errors.length, 0);
  expect('IADs', JSON.stringify(config.iads.map((a) => [a.first, a.count, a.cls, a.sub])), '[[0,2,2,2],[2,2,2,2]]');
  expect('interfaces', JSON.stringify(config.interfaces.map((i) => [i.number, i.cls, i.sub, i.numEndpoints])),
         '[[0,2,2,1],[1,10,0,2],[2,2,2,1],[3,10,0,2]]');
  for (const n of [0, 2]) {
    const itf = config.interfaces.find((i) => i.number === n);
    expect(`interface ${n} string`, strings[itf?.iInterface], STOCK.interfaceString);
  }
  expect('unions', JSON.stringify(config.unions), '[{"master":0,"slave":1},{"master":2,"slave":3}]');
  expect('call management data interfaces', JSON.stringify(config.callManagement.map((c) => c.dataInterface)), '[1,3]');
  expect('endpoints', JSON.stringify(config.endpoints.map((e) => [e.itf, e.address, e.attributes & 3, e.maxPacket])),
         '[[0,129,3,8],[1,2,2,64],[1,130,2,64],[2,131,3,8],[3,4,2,64],[3,132,2,64]]');
  return bad;
}

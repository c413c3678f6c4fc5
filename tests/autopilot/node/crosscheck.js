// The independent side of tests/autopilot/mavlink_node_crosscheck.cc: node-mavlink (its
// own parser and serializer, with tables generated from the MAVLink XML by its authors).
//
//   node crosscheck.js info    one line per message id below: id CRC_EXTRA full_length
//   node crosscheck.js emit    hex frames of each message, serialized by node-mavlink,
//                              each followed by its fields as name=value (fields())
//   node crosscheck.js echo    hex frames on stdin, concatenated into one stream, split
//                              and parsed by node-mavlink and serialized again: one hex
//                              line per frame, then "crc_errors N"
//
// The package comes from package.json / package-lock.json beside this file, installed into
// the build tree by tests/autopilot/node_crosscheck.sh (NODE_PATH names it).
'use strict';
const mav = require('node-mavlink');

const IDS = [0, 2, 11, 22, 23, 33, 75, 76, 77, 93, 107, 113, 115, 245, 253];
const REGISTRY = { ...mav.minimal.REGISTRY, ...mav.standard.REGISTRY, ...mav.common.REGISTRY };
const MAGIC = mav.MSG_ID_MAGIC_NUMBER;

// A deterministic generator (xorshift32): the same frames on every run.
let state = 0x12345678;
function next() {
  state ^= state << 13; state >>>= 0;
  state ^= state >>> 17;
  state ^= state << 5; state >>>= 0;
  return state;
}

function value(type) {
  switch (type) {
    case 'uint8_t': return next() & 0xFF;
    case 'int8_t': return (next() & 0xFF) - 128;
    case 'uint16_t': return next() & 0xFFFF;
    case 'int16_t': return (next() & 0xFFFF) - 32768;
    case 'uint32_t': return next();
    case 'int32_t': return next() | 0;
    case 'uint64_t': return (BigInt(next()) << 32n) | BigInt(next());
    case 'int64_t': return BigInt.asIntN(64, (BigInt(next()) << 32n) | BigInt(next()));
    case 'float': return Math.fround((next() / 0xFFFFFFFF - 0.5) * 2000);
    case 'double': return (next() / 0xFFFFFFFF - 0.5) * 1e6;
    default: throw new Error('no value for ' + type);
  }
}

function fill(clazz, all) {
  const m = new clazz();
  clazz.FIELDS.forEach((f, i) => {
    const type = f.type.replace(/\[\d*\]$/, '').replace('_mavlink_version', '');
    if (type === 'char') {
      const n = 1 + (next() % f.length);
      m[f.name] = Array.from({ length: n }, () => String.fromCharCode(32 + next() % 95)).join('');
    } else if (f.length > 0) {
      m[f.name] = Array.from({ length: f.length }, () => (all || i === 0 ? value(type) : 0));
    } else {
      m[f.name] = all || i === 0 ? value(type) : (type.endsWith('64_t') ? 0n : 0);
    }
  });
  return m;
}

// A message's fields in wire order as name=value, the name as in the XML: integers in
// decimal, floats as the hex of their IEEE bits, text as the hex of its bytes, arrays
// comma-separated. mavlink_node_crosscheck.cc prints its decoding the same way.
function fields(clazz, m) {
  const show = (type, v) => {
    if (type.startsWith('float')) {
      const b = Buffer.alloc(4);
      b.writeFloatLE(v);
      return '0x' + b.readUInt32LE().toString(16).padStart(8, '0');
    }
    return v.toString();
  };
  return clazz.FIELDS.map(f => {
    const v = m[f.name];
    if (f.type.startsWith('char')) return f.source + '=' + Buffer.from(v, 'latin1').toString('hex');
    const shown = f.length > 0 ? v.map(e => show(f.type, e)).join(',') : show(f.type, v);
    return f.source + '=' + shown;
  }).join(' ');
}

function emit() {
  let seq = 0;
  for (const id of IDS) {
    const clazz = REGISTRY[id];
    // Every field random, then only the first (the rest zero: a truncated payload).
    for (const all of [true, false]) {
      const protocol = new mav.MavLinkProtocolV2(1 + (next() % 254), next() & 0xFF);
      const m = fill(clazz, all);
      console.log(protocol.serialize(m, seq++ & 0xFF).toString('hex'), fields(clazz, m));
    }
  }
}

function info() {
  for (const id of IDS) console.log(id, MAGIC[id], REGISTRY[id].PAYLOAD_LENGTH);
}

function echo() {
  const input = require('fs').readFileSync(0, 'utf8').split(/\s+/).filter(s => s.length);
  const stream = new (require('stream').PassThrough)();
  let crcErrors = 0;
  const out = [];
  const packets = stream
    .pipe(new mav.MavLinkPacketSplitter({}, { onCrcError: () => crcErrors++, magicNumbers: MAGIC }))
    .pipe(new mav.MavLinkPacketParser());
  packets.on('data', packet => {
    const h = packet.header;
    const clazz = REGISTRY[h.msgid];
    const message = packet.protocol.data(packet.payload, clazz);
    const protocol = new mav.MavLinkProtocolV2(h.sysid, h.compid);
    out.push(protocol.serialize(message, h.seq).toString('hex'));
  });
  packets.on('end', () => {
    out.forEach(line => console.log(line));
    console.log('crc_errors', crcErrors);
  });
  stream.end(Buffer.concat(input.map(hex => Buffer.from(hex, 'hex'))));
}

({ info, emit, echo })[process.argv[2]]();

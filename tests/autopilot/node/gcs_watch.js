// A second ground station beside quadsim (ctest autopilot/px4_second_gcs): node-mavlink, an
// implementation independent of quadsim's, listens on UDP 14550 where PX4's normal GCS link
// sends (as QGroundControl would), and reports what one PX4 system told it. It reads until
// stdin closes (the test closes it when the flight is over), then prints one JSON line:
//   {"system": S, "heartbeats": N, "position_messages": M, "max_relative_alt_m": H, "armed_seen": B}
//   node gcs_watch.js SYSTEM_ID
'use strict';
const dgram = require('dgram');
const { PassThrough } = require('stream');
const mav = require('node-mavlink');

const REGISTRY = { ...mav.minimal.REGISTRY, ...mav.common.REGISTRY };
const system = Number(process.argv[2]);
const seen = { system, heartbeats: 0, position_messages: 0, max_relative_alt_m: -1e9, armed_seen: false };

const stream = new PassThrough();
const packets = stream
  .pipe(new mav.MavLinkPacketSplitter({}, { magicNumbers: mav.MSG_ID_MAGIC_NUMBER }))
  .pipe(new mav.MavLinkPacketParser());
packets.on('data', (packet) => {
  if (packet.header.sysid !== system) return;
  const clazz = REGISTRY[packet.header.msgid];
  if (!clazz) return;
  const m = packet.protocol.data(packet.payload, clazz);
  if (clazz === mav.minimal.Heartbeat) {
    seen.heartbeats++;
    if (m.baseMode & 0x80) seen.armed_seen = true;
  } else if (clazz === mav.common.GlobalPositionInt) {
    seen.position_messages++;
    seen.max_relative_alt_m = Math.max(seen.max_relative_alt_m, m.relativeAlt / 1000);
  }
});

const socket = dgram.createSocket('udp4');
socket.on('message', (buf) => stream.write(buf));
socket.bind(14550, '127.0.0.1', () => console.error('gcs_watch: listening on udp 127.0.0.1:14550'));
process.stdin.resume();
process.stdin.on('end', () => {
  socket.close();
  console.log(JSON.stringify(seen));
  process.exit(0);
});

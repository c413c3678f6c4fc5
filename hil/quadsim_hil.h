/* quadsim hardware-in-the-loop protocols (docs/hil-protocol.md): pack and parse the framed
 * messages, the raw FlightGear-rig layout and the ASCII serial sentences.
 *
 * Dependency-free C99 (no allocation, no globals), so that firmware can include it as it
 * is: stdint, stddef, string and math; the ASCII helpers also use stdio (snprintf) and
 * stdlib (strtoul, strtod). qshl_ascii_format_state / _command print floats with %f and
 * %g: with newlib-nano, link float printf support (-u _printf_float) or they print
 * nothing for the numbers. The framed and raw functions need neither.
 * Every multi-byte field is little-endian on the wire
 * whatever the host's byte order; floats are IEEE 754 binary32/binary64. quadsim and
 * quadsim-fc both use this file, so the tests exercise it on both ends.
 */
#ifndef QUADSIM_HIL_H_
#define QUADSIM_HIL_H_

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Framed protocol ------------------------------------------------------------------ */

#define QSHL_MAGIC 0x4C485351u /* "QSHL" as bytes on the wire: 'Q' 'S' 'H' 'L' */
#define QSHL_VERSION 1
#define QSHL_HEADER_BYTES 20 /* magic 4, version 1, type 1, length 2, seq 4, time_ns 8 */
#define QSHL_CRC_BYTES 4
#define QSHL_MAX_MOTORS 8
#define QSHL_MAX_IMU 16 /* IMU samples per state message */
#define QSHL_MAX_MESSAGE_BYTES 1024

enum qshl_type { QSHL_STATE = 1, QSHL_COMMAND = 2, QSHL_BYE = 3 };

/* Results of the parse functions. */
enum qshl_result {
  QSHL_OK = 0,
  QSHL_ERR_TRUNCATED = 1, /* shorter than its header or than its length field says */
  QSHL_ERR_OVERSIZED = 2, /* longer than its length field says */
  QSHL_ERR_MAGIC = 3,
  QSHL_ERR_VERSION = 4,
  QSHL_ERR_CRC = 5,
  QSHL_ERR_TYPE = 6,  /* a valid message of another type */
  QSHL_ERR_COUNT = 7, /* motor or IMU count out of range, or inconsistent with the length */
  QSHL_ERR_NAN = 8,   /* a command that is not a finite number */
  QSHL_ERR_RANGE = 9  /* a command outside [0, 1] */
};

/* Flags of a state message. */
#define QSHL_FLAG_ARMED 0x0001u
/* Which of the single samples are new since the previous state message. */
#define QSHL_FRESH_BARO 0x01u
#define QSHL_FRESH_MAG 0x02u
#define QSHL_FRESH_GPS 0x04u

/* Set-point modes (quadsim's Setpoint::Mode). */
enum qshl_sp_mode { QSHL_SP_IDLE = 0, QSHL_SP_POSITION = 1, QSHL_SP_ATTITUDE = 2 };

typedef struct {
  uint32_t tick;       /* physics tick of the sample: t = tick * dt */
  float gyro_radps[3]; /* body FLU */
  float accel_mps2[3]; /* specific force, body FLU (+9.81 on z at rest) */
} qshl_imu;

typedef struct {
  uint32_t tick;
  float alt_m; /* ISA pressure altitude above mean sea level */
  float pressure_pa;
} qshl_baro;

typedef struct {
  uint32_t tick;
  float field_gauss[3]; /* body FLU */
} qshl_mag;

typedef struct {
  uint32_t tick;          /* when the receiver output it */
  uint32_t measured_tick; /* the instant it describes (tick - latency) */
  double lat_deg, lon_deg;
  float alt_m;
  float vel_ned_mps[3];
  float eph_m, epv_m;
} qshl_gps;

/* quadsim -> controller, once per exchange. */
typedef struct {
  uint32_t seq;     /* increases by one per new state; a resent state keeps its number */
  uint64_t time_ns; /* simulation time */
  uint32_t tick;    /* physics tick */
  uint32_t dt_ns;   /* physics step */
  uint16_t flags;   /* QSHL_FLAG_* */
  uint8_t n_motors; /* 1..QSHL_MAX_MOTORS */
  uint8_t n_imu;    /* IMU samples since the previous state, oldest first, 0..QSHL_MAX_IMU */
  uint8_t fresh;    /* QSHL_FRESH_* */
  uint8_t gps_fix;  /* 0 none, 3 3-D (MAVLink GPS_FIX_TYPE); quadsim sends no other value */
  qshl_imu imu[QSHL_MAX_IMU];
  qshl_baro baro;
  qshl_mag mag;
  qshl_gps gps;
  /* Truth: CoM position and velocity, world ENU [m, m/s]; attitude R_WB as quaternion
   * w, x, y, z; body rates FLU [rad/s]. */
  float pos_m[3], vel_mps[3], quat_wxyz[4], rates_radps[3];
  /* The simulator's commander's set point (takeoff, goto, land, sticks). */
  uint8_t sp_mode;            /* qshl_sp_mode */
  uint8_t sp_climb_rate_mode; /* attitude mode: follow sp_climb_rate_mps, not sp_pos_m[2] */
  float sp_pos_m[3], sp_vel_ff_mps[3];
  float sp_yaw_rad, sp_roll_rad, sp_pitch_rad, sp_climb_rate_mps, sp_speed_limit_mps;
  float omega_radps[QSHL_MAX_MOTORS]; /* rotor speeds (ESC telemetry) */
} qshl_state;

/* controller -> quadsim: the answer to state `seq`. */
typedef struct {
  uint32_t seq; /* the seq of the state it answers */
  uint64_t time_ns;
  uint8_t n_motors;
  float sigma[QSHL_MAX_MOTORS]; /* throttle per channel, [0, 1] */
} qshl_command;

/* CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, initial value and final XOR
 * 0xFFFFFFFF), the zlib/Ethernet CRC; "123456789" -> 0xCBF43926. Half-byte table. */
static inline uint32_t qshl_crc32(const uint8_t* data, size_t n) {
  static const uint32_t kTable[16] = {
      0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
      0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
      0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};
  uint32_t crc = 0xFFFFFFFFu;
  size_t i;
  for (i = 0; i < n; ++i) {
    crc ^= data[i];
    crc = (crc >> 4) ^ kTable[crc & 0x0Fu];
    crc = (crc >> 4) ^ kTable[crc & 0x0Fu];
  }
  return crc ^ 0xFFFFFFFFu;
}

/* Little-endian field writers and readers; p advances. */
static inline void qshl_put_u8(uint8_t** p, uint8_t v) { *(*p)++ = v; }
static inline void qshl_put_u16(uint8_t** p, uint16_t v) {
  qshl_put_u8(p, (uint8_t)(v & 0xFFu));
  qshl_put_u8(p, (uint8_t)(v >> 8));
}
static inline void qshl_put_u32(uint8_t** p, uint32_t v) {
  qshl_put_u16(p, (uint16_t)(v & 0xFFFFu));
  qshl_put_u16(p, (uint16_t)(v >> 16));
}
static inline void qshl_put_u64(uint8_t** p, uint64_t v) {
  qshl_put_u32(p, (uint32_t)(v & 0xFFFFFFFFu));
  qshl_put_u32(p, (uint32_t)(v >> 32));
}
static inline void qshl_put_f32(uint8_t** p, float v) {
  uint32_t u;
  memcpy(&u, &v, 4);
  qshl_put_u32(p, u);
}
static inline void qshl_put_f64(uint8_t** p, double v) {
  uint64_t u;
  memcpy(&u, &v, 8);
  qshl_put_u64(p, u);
}
static inline uint8_t qshl_get_u8(const uint8_t** p) { return *(*p)++; }
static inline uint16_t qshl_get_u16(const uint8_t** p) {
  uint16_t lo = qshl_get_u8(p);
  return (uint16_t)(lo | (uint16_t)(qshl_get_u8(p) << 8));
}
static inline uint32_t qshl_get_u32(const uint8_t** p) {
  uint32_t lo = qshl_get_u16(p);
  return lo | ((uint32_t)qshl_get_u16(p) << 16);
}
static inline uint64_t qshl_get_u64(const uint8_t** p) {
  uint64_t lo = qshl_get_u32(p);
  return lo | ((uint64_t)qshl_get_u32(p) << 32);
}
static inline float qshl_get_f32(const uint8_t** p) {
  uint32_t u = qshl_get_u32(p);
  float v;
  memcpy(&v, &u, 4);
  return v;
}
static inline double qshl_get_f64(const uint8_t** p) {
  uint64_t u = qshl_get_u64(p);
  double v;
  memcpy(&v, &u, 8);
  return v;
}

/* Size in bytes of each message on the wire. */
static inline size_t qshl_state_bytes(unsigned n_imu, unsigned n_motors) {
  return QSHL_HEADER_BYTES + 16 + 28u * n_imu + 12 + 16 + 48 + 52 + 44 + 4u * n_motors +
         QSHL_CRC_BYTES;
}
static inline size_t qshl_command_bytes(unsigned n_motors) {
  return QSHL_HEADER_BYTES + 4 + 4u * n_motors + QSHL_CRC_BYTES;
}
static inline size_t qshl_bye_bytes(void) { return QSHL_HEADER_BYTES + QSHL_CRC_BYTES; }

/* Writes the header; `length` is the whole message's. */
static inline void qshl_put_header(uint8_t** p, uint8_t type, size_t length, uint32_t seq,
                                   uint64_t time_ns) {
  qshl_put_u32(p, QSHL_MAGIC);
  qshl_put_u8(p, QSHL_VERSION);
  qshl_put_u8(p, type);
  qshl_put_u16(p, (uint16_t)length);
  qshl_put_u32(p, seq);
  qshl_put_u64(p, time_ns);
}

/* Appends the CRC of buf[0, end - buf) at end. */
static inline void qshl_put_crc(uint8_t* buf, uint8_t** end) {
  qshl_put_u32(end, qshl_crc32(buf, (size_t)(*end - buf)));
}

/* Total length announced by a message's header, or 0 if the first bytes are not a header of
 * this version (for finding message boundaries in a byte stream). */
static inline size_t qshl_peek_length(const uint8_t* buf, size_t n) {
  const uint8_t* p = buf;
  uint16_t length;
  if (n < 8) return 0;
  if (qshl_get_u32(&p) != QSHL_MAGIC) return 0;
  if (qshl_get_u8(&p) != QSHL_VERSION) return 0;
  (void)qshl_get_u8(&p);
  length = qshl_get_u16(&p);
  if (length < QSHL_HEADER_BYTES + QSHL_CRC_BYTES || length > QSHL_MAX_MESSAGE_BYTES) return 0;
  return length;
}

/* Checks size, CRC, magic, version and type; on success *p points past the header. The CRC
 * is checked first, so any corrupted byte reads as QSHL_ERR_CRC. */
static inline int qshl_check(const uint8_t* buf, size_t n, uint8_t type, const uint8_t** p,
                             uint32_t* seq, uint64_t* time_ns) {
  const uint8_t* q;
  uint32_t crc;
  uint16_t length;
  if (n < QSHL_HEADER_BYTES + QSHL_CRC_BYTES) return QSHL_ERR_TRUNCATED;
  q = buf + 6;
  length = qshl_get_u16(&q);
  if (n < length) return QSHL_ERR_TRUNCATED;
  if (n > length) return QSHL_ERR_OVERSIZED;
  q = buf + n - QSHL_CRC_BYTES;
  crc = qshl_get_u32(&q);
  if (crc != qshl_crc32(buf, n - QSHL_CRC_BYTES)) return QSHL_ERR_CRC;
  q = buf;
  if (qshl_get_u32(&q) != QSHL_MAGIC) return QSHL_ERR_MAGIC;
  if (qshl_get_u8(&q) != QSHL_VERSION) return QSHL_ERR_VERSION;
  if (qshl_get_u8(&q) != type) return QSHL_ERR_TYPE;
  (void)qshl_get_u16(&q);
  *seq = qshl_get_u32(&q);
  *time_ns = qshl_get_u64(&q);
  *p = q;
  return QSHL_OK;
}

/* Packs a state; returns its size, or 0 if the counts are out of range or cap too small. */
static inline size_t qshl_pack_state(const qshl_state* s, uint8_t* buf, size_t cap) {
  uint8_t* p = buf;
  size_t n = qshl_state_bytes(s->n_imu, s->n_motors), i;
  int k;
  if (s->n_motors < 1 || s->n_motors > QSHL_MAX_MOTORS || s->n_imu > QSHL_MAX_IMU || cap < n)
    return 0;
  qshl_put_header(&p, QSHL_STATE, n, s->seq, s->time_ns);
  qshl_put_u32(&p, s->tick);
  qshl_put_u32(&p, s->dt_ns);
  qshl_put_u16(&p, s->flags);
  qshl_put_u8(&p, s->n_motors);
  qshl_put_u8(&p, s->n_imu);
  qshl_put_u8(&p, s->fresh);
  qshl_put_u8(&p, s->gps_fix);
  qshl_put_u8(&p, s->sp_mode);
  qshl_put_u8(&p, s->sp_climb_rate_mode);
  for (i = 0; i < s->n_imu; ++i) {
    qshl_put_u32(&p, s->imu[i].tick);
    for (k = 0; k < 3; ++k) qshl_put_f32(&p, s->imu[i].gyro_radps[k]);
    for (k = 0; k < 3; ++k) qshl_put_f32(&p, s->imu[i].accel_mps2[k]);
  }
  qshl_put_u32(&p, s->baro.tick);
  qshl_put_f32(&p, s->baro.alt_m);
  qshl_put_f32(&p, s->baro.pressure_pa);
  qshl_put_u32(&p, s->mag.tick);
  for (k = 0; k < 3; ++k) qshl_put_f32(&p, s->mag.field_gauss[k]);
  qshl_put_u32(&p, s->gps.tick);
  qshl_put_u32(&p, s->gps.measured_tick);
  qshl_put_f64(&p, s->gps.lat_deg);
  qshl_put_f64(&p, s->gps.lon_deg);
  qshl_put_f32(&p, s->gps.alt_m);
  for (k = 0; k < 3; ++k) qshl_put_f32(&p, s->gps.vel_ned_mps[k]);
  qshl_put_f32(&p, s->gps.eph_m);
  qshl_put_f32(&p, s->gps.epv_m);
  for (k = 0; k < 3; ++k) qshl_put_f32(&p, s->pos_m[k]);
  for (k = 0; k < 3; ++k) qshl_put_f32(&p, s->vel_mps[k]);
  for (k = 0; k < 4; ++k) qshl_put_f32(&p, s->quat_wxyz[k]);
  for (k = 0; k < 3; ++k) qshl_put_f32(&p, s->rates_radps[k]);
  for (k = 0; k < 3; ++k) qshl_put_f32(&p, s->sp_pos_m[k]);
  for (k = 0; k < 3; ++k) qshl_put_f32(&p, s->sp_vel_ff_mps[k]);
  qshl_put_f32(&p, s->sp_yaw_rad);
  qshl_put_f32(&p, s->sp_roll_rad);
  qshl_put_f32(&p, s->sp_pitch_rad);
  qshl_put_f32(&p, s->sp_climb_rate_mps);
  qshl_put_f32(&p, s->sp_speed_limit_mps);
  for (i = 0; i < s->n_motors; ++i) qshl_put_f32(&p, s->omega_radps[i]);
  qshl_put_crc(buf, &p);
  return n;
}

static inline int qshl_parse_state(const uint8_t* buf, size_t n, qshl_state* s) {
  const uint8_t* p;
  size_t i;
  int k, r;
  memset(s, 0, sizeof(*s));
  r = qshl_check(buf, n, QSHL_STATE, &p, &s->seq, &s->time_ns);
  if (r != QSHL_OK) return r;
  if (n < qshl_state_bytes(0, 1)) return QSHL_ERR_COUNT;
  s->tick = qshl_get_u32(&p);
  s->dt_ns = qshl_get_u32(&p);
  s->flags = qshl_get_u16(&p);
  s->n_motors = qshl_get_u8(&p);
  s->n_imu = qshl_get_u8(&p);
  s->fresh = qshl_get_u8(&p);
  s->gps_fix = qshl_get_u8(&p);
  s->sp_mode = qshl_get_u8(&p);
  s->sp_climb_rate_mode = qshl_get_u8(&p);
  if (s->n_motors < 1 || s->n_motors > QSHL_MAX_MOTORS || s->n_imu > QSHL_MAX_IMU ||
      n != qshl_state_bytes(s->n_imu, s->n_motors))
    return QSHL_ERR_COUNT;
  for (i = 0; i < s->n_imu; ++i) {
    s->imu[i].tick = qshl_get_u32(&p);
    for (k = 0; k < 3; ++k) s->imu[i].gyro_radps[k] = qshl_get_f32(&p);
    for (k = 0; k < 3; ++k) s->imu[i].accel_mps2[k] = qshl_get_f32(&p);
  }
  s->baro.tick = qshl_get_u32(&p);
  s->baro.alt_m = qshl_get_f32(&p);
  s->baro.pressure_pa = qshl_get_f32(&p);
  s->mag.tick = qshl_get_u32(&p);
  for (k = 0; k < 3; ++k) s->mag.field_gauss[k] = qshl_get_f32(&p);
  s->gps.tick = qshl_get_u32(&p);
  s->gps.measured_tick = qshl_get_u32(&p);
  s->gps.lat_deg = qshl_get_f64(&p);
  s->gps.lon_deg = qshl_get_f64(&p);
  s->gps.alt_m = qshl_get_f32(&p);
  for (k = 0; k < 3; ++k) s->gps.vel_ned_mps[k] = qshl_get_f32(&p);
  s->gps.eph_m = qshl_get_f32(&p);
  s->gps.epv_m = qshl_get_f32(&p);
  for (k = 0; k < 3; ++k) s->pos_m[k] = qshl_get_f32(&p);
  for (k = 0; k < 3; ++k) s->vel_mps[k] = qshl_get_f32(&p);
  for (k = 0; k < 4; ++k) s->quat_wxyz[k] = qshl_get_f32(&p);
  for (k = 0; k < 3; ++k) s->rates_radps[k] = qshl_get_f32(&p);
  for (k = 0; k < 3; ++k) s->sp_pos_m[k] = qshl_get_f32(&p);
  for (k = 0; k < 3; ++k) s->sp_vel_ff_mps[k] = qshl_get_f32(&p);
  s->sp_yaw_rad = qshl_get_f32(&p);
  s->sp_roll_rad = qshl_get_f32(&p);
  s->sp_pitch_rad = qshl_get_f32(&p);
  s->sp_climb_rate_mps = qshl_get_f32(&p);
  s->sp_speed_limit_mps = qshl_get_f32(&p);
  for (i = 0; i < s->n_motors; ++i) s->omega_radps[i] = qshl_get_f32(&p);
  return QSHL_OK;
}

static inline size_t qshl_pack_command(const qshl_command* c, uint8_t* buf, size_t cap) {
  uint8_t* p = buf;
  size_t n = qshl_command_bytes(c->n_motors), i;
  if (c->n_motors < 1 || c->n_motors > QSHL_MAX_MOTORS || cap < n) return 0;
  qshl_put_header(&p, QSHL_COMMAND, n, c->seq, c->time_ns);
  qshl_put_u8(&p, c->n_motors);
  qshl_put_u8(&p, 0);
  qshl_put_u16(&p, 0);
  for (i = 0; i < c->n_motors; ++i) qshl_put_f32(&p, c->sigma[i]);
  qshl_put_crc(buf, &p);
  return n;
}

/* Parses a command; rejects non-finite (QSHL_ERR_NAN) and out-of-range (QSHL_ERR_RANGE)
 * throttles. */
static inline int qshl_parse_command(const uint8_t* buf, size_t n, qshl_command* c) {
  const uint8_t* p;
  size_t i;
  int r;
  memset(c, 0, sizeof(*c));
  r = qshl_check(buf, n, QSHL_COMMAND, &p, &c->seq, &c->time_ns);
  if (r != QSHL_OK) return r;
  if (n < qshl_command_bytes(1)) return QSHL_ERR_COUNT;
  c->n_motors = qshl_get_u8(&p);
  p += 3;
  if (c->n_motors < 1 || c->n_motors > QSHL_MAX_MOTORS || n != qshl_command_bytes(c->n_motors))
    return QSHL_ERR_COUNT;
  for (i = 0; i < c->n_motors; ++i) c->sigma[i] = qshl_get_f32(&p);
  for (i = 0; i < c->n_motors; ++i)
    if (!isfinite(c->sigma[i])) return QSHL_ERR_NAN;
  for (i = 0; i < c->n_motors; ++i)
    if (c->sigma[i] < 0.0f || c->sigma[i] > 1.0f) return QSHL_ERR_RANGE;
  return QSHL_OK;
}

/* The end of a run: quadsim sends one BYE after its last state. */
static inline size_t qshl_pack_bye(uint32_t seq, uint64_t time_ns, uint8_t* buf, size_t cap) {
  uint8_t* p = buf;
  if (cap < qshl_bye_bytes()) return 0;
  qshl_put_header(&p, QSHL_BYE, qshl_bye_bytes(), seq, time_ns);
  qshl_put_crc(buf, &p);
  return qshl_bye_bytes();
}

/* Type of a message that passes the size, CRC, magic and version checks, or 0. */
static inline int qshl_message_type(const uint8_t* buf, size_t n) {
  const uint8_t* p;
  uint32_t seq;
  uint64_t t;
  int type;
  if (n < QSHL_HEADER_BYTES + QSHL_CRC_BYTES) return 0;
  type = buf[5];
  return qshl_check(buf, n, (uint8_t)type, &p, &seq, &t) == QSHL_OK ? type : 0;
}

/* ---- Raw protocol (the FlightGear rig's layout) ---------------------------------------- */

#define QSHL_RAW_STATE_FLOATS 9
#define QSHL_RAW_STATE_BYTES 36

/* state: roll, pitch, yaw [rad]; x, y, z [m] world ENU; p, q, r [rad/s] body FLU. */
static inline void qshl_raw_pack_state(const float state[9], uint8_t out[36]) {
  uint8_t* p = out;
  int i;
  for (i = 0; i < 9; ++i) qshl_put_f32(&p, state[i]);
}
static inline void qshl_raw_parse_state(const uint8_t in[36], float state[9]) {
  const uint8_t* p = in;
  int i;
  for (i = 0; i < 9; ++i) state[i] = qshl_get_f32(&p);
}
/* n_motors little-endian float32 throttles. */
static inline size_t qshl_raw_pack_command(const float* sigma, unsigned n_motors, uint8_t* out) {
  uint8_t* p = out;
  unsigned i;
  for (i = 0; i < n_motors; ++i) qshl_put_f32(&p, sigma[i]);
  return 4u * n_motors;
}
/* QSHL_OK, QSHL_ERR_TRUNCATED / QSHL_ERR_OVERSIZED (wrong size), QSHL_ERR_NAN, QSHL_ERR_RANGE. */
static inline int qshl_raw_parse_command(const uint8_t* in, size_t n, unsigned n_motors,
                                         float* sigma) {
  const uint8_t* p = in;
  unsigned i;
  if (n < 4u * n_motors) return QSHL_ERR_TRUNCATED;
  if (n > 4u * n_motors) return QSHL_ERR_OVERSIZED;
  for (i = 0; i < n_motors; ++i) sigma[i] = qshl_get_f32(&p);
  for (i = 0; i < n_motors; ++i)
    if (!isfinite(sigma[i])) return QSHL_ERR_NAN;
  for (i = 0; i < n_motors; ++i)
    if (sigma[i] < 0.0f || sigma[i] > 1.0f) return QSHL_ERR_RANGE;
  return QSHL_OK;
}

/* ---- ASCII serial sentences ------------------------------------------------------------ */
/* "$STA,seq,t_s,roll,pitch,yaw,x,y,z,p,q,r*CS\r\n" and "$CMD,seq,s0,...,sN-1*CS\r\n": CS is
 * two upper-case hex digits, the XOR of every character between '$' and '*' (NMEA 0183). */

#define QSHL_ASCII_MAX_LINE 256

static inline uint8_t qshl_nmea_checksum(const char* s, size_t n) {
  uint8_t x = 0;
  size_t i;
  for (i = 0; i < n; ++i) x ^= (uint8_t)s[i];
  return x;
}

/* Appends "*CS\r\n" to the body written at out[0, n) ("$..."); returns the total length. */
static inline size_t qshl_ascii_finish(char* out, size_t n, size_t cap) {
  int m;
  if (n < 1 || n + 6 > cap) return 0;
  m = snprintf(out + n, cap - n, "*%02X\r\n", qshl_nmea_checksum(out + 1, n - 1));
  return m == 5 ? n + 5 : 0;
}

static inline size_t qshl_ascii_format_state(char* out, size_t cap, uint32_t seq, double t_s,
                                             const float state[9]) {
  int n = snprintf(out, cap, "$STA,%lu,%.6f,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g",
                   (unsigned long)seq, t_s, state[0], state[1], state[2], state[3], state[4],
                   state[5], state[6], state[7], state[8]);
  if (n < 0 || (size_t)n >= cap) return 0;
  return qshl_ascii_finish(out, (size_t)n, cap);
}

static inline size_t qshl_ascii_format_command(char* out, size_t cap, uint32_t seq,
                                               const float* sigma, unsigned n_motors) {
  int n = snprintf(out, cap, "$CMD,%lu", (unsigned long)seq);
  unsigned i;
  if (n < 0 || (size_t)n >= cap) return 0;
  for (i = 0; i < n_motors; ++i) {
    int m = snprintf(out + n, cap - (size_t)n, ",%.6f", sigma[i]);
    if (m < 0 || (size_t)(n + m) >= cap) return 0;
    n += m;
  }
  return qshl_ascii_finish(out, (size_t)n, cap);
}

/* Reads a sequence number at p: decimal digits only (no sign, point, exponent or blank),
 * at most 4294967295. Returns 1 and sets *value and *end past the digits, or 0. */
static inline int qshl_ascii_parse_u32(const char* p, uint32_t* value, const char** end) {
  uint64_t v = 0;
  const char* q = p;
  while (*q >= '0' && *q <= '9') {
    v = v * 10u + (uint64_t)(*q - '0');
    if (v > 0xFFFFFFFFu) return 0;
    ++q;
  }
  if (q == p) return 0;
  *value = (uint32_t)v;
  *end = q;
  return 1;
}

/* qshl_ascii_parse and qshl_ascii_parse_seq: seq NULL, or the first field is a u32. */
static inline int qshl_ascii_split(const char* line, size_t n, const char* tag, uint32_t* seq,
                                   double* fields, unsigned n_fields) {
  char buf[QSHL_ASCII_MAX_LINE + 1];
  size_t star, tag_len = strlen(tag);
  unsigned cs, count = 0;
  char* p;
  char* end;
  while (n > 0 && (line[n - 1] == '\r' || line[n - 1] == '\n')) --n;
  if (n > QSHL_ASCII_MAX_LINE) return QSHL_ERR_OVERSIZED;
  if (n < 4 || line[0] != '$' || line[n - 3] != '*') return QSHL_ERR_TRUNCATED;
  star = n - 3;
  memcpy(buf, line, n);
  buf[n] = '\0';
  cs = (unsigned)strtoul(buf + star + 1, &end, 16);
  if (end != buf + n) return QSHL_ERR_TRUNCATED;
  if (cs != qshl_nmea_checksum(buf + 1, star - 1)) return QSHL_ERR_CRC;
  if (star < 1 + tag_len || memcmp(buf + 1, tag, tag_len) != 0 ||
      (buf[1 + tag_len] != ',' && buf[1 + tag_len] != '*'))
    return QSHL_ERR_TYPE;
  buf[star] = '\0';
  p = buf + 1 + tag_len;
  if (seq != NULL) {
    const char* after;
    if (*p != ',' || !qshl_ascii_parse_u32(p + 1, seq, &after) || (*after != ',' && *after != '\0'))
      return QSHL_ERR_COUNT;
    p = buf + (after - buf);
  }
  while (*p == ',') {
    double v;
    ++p;
    v = strtod(p, &end);
    if (end == p || (*end != ',' && *end != '\0')) return QSHL_ERR_COUNT;
    if (count < n_fields) fields[count] = v;
    ++count;
    p = end;
  }
  return count == n_fields ? QSHL_OK : QSHL_ERR_COUNT;
}

/* Splits a sentence "$TAG,f1,...,fK*CS" (trailing \r\n optional) after checking its checksum;
 * writes up to max_fields numbers. Returns QSHL_OK, QSHL_ERR_TRUNCATED (no '*CS'),
 * QSHL_ERR_CRC (checksum), QSHL_ERR_TYPE (other tag), QSHL_ERR_COUNT (not a number or
 * wrong count), QSHL_ERR_OVERSIZED (longer than QSHL_ASCII_MAX_LINE). */
static inline int qshl_ascii_parse(const char* line, size_t n, const char* tag, double* fields,
                                   unsigned n_fields) {
  return qshl_ascii_split(line, n, tag, NULL, fields, n_fields);
}

/* "$TAG,seq,f1,...,fK*CS": as qshl_ascii_parse, with the first field read as the sequence
 * number (decimal digits, 0..4294967295; anything else, such as -5, 1.5 or 4294967296, is
 * QSHL_ERR_COUNT) and the K = n_fields numbers after it into fields. */
static inline int qshl_ascii_parse_seq(const char* line, size_t n, const char* tag, uint32_t* seq,
                                       double* fields, unsigned n_fields) {
  return qshl_ascii_split(line, n, tag, seq, fields, n_fields);
}

#ifdef __cplusplus
}
#endif

#endif /* QUADSIM_HIL_H_ */

/* hil/quadsim_hil.h compiled as strict C99 (-std=c99 -pedantic), as firmware would: a
 * command and a state packed and parsed back, and the CRC-32 check value. Exit 0 = pass. */
#include <stdio.h>

#include "hil/quadsim_hil.h"

static int failures = 0;
#define CHECK(cond)                                              \
  do {                                                           \
    if (!(cond)) {                                               \
      fprintf(stderr, "%s:%d: failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                \
    }                                                            \
  } while (0)

int main(void) {
  uint8_t buf[QSHL_MAX_MESSAGE_BYTES];
  qshl_command c, c2;
  qshl_state s, s2;
  size_t n;
  CHECK(qshl_crc32((const uint8_t*)"123456789", 9) == 0xCBF43926u);

  memset(&c, 0, sizeof(c));
  c.seq = 9;
  c.n_motors = 6;
  c.sigma[5] = 0.875f;
  n = qshl_pack_command(&c, buf, sizeof(buf));
  CHECK(n == qshl_command_bytes(6));
  CHECK(qshl_parse_command(buf, n, &c2) == QSHL_OK);
  CHECK(c2.seq == 9 && c2.n_motors == 6 && c2.sigma[5] == 0.875f);

  memset(&s, 0, sizeof(s));
  s.seq = 3;
  s.n_motors = 4;
  s.n_imu = 16;
  s.imu[15].tick = 1234;
  s.imu[15].accel_mps2[2] = 9.81f;
  s.gps.lon_deg = -122.375;
  n = qshl_pack_state(&s, buf, sizeof(buf));
  CHECK(n == qshl_state_bytes(16, 4));
  CHECK(n <= QSHL_MAX_MESSAGE_BYTES);
  CHECK(qshl_parse_state(buf, n, &s2) == QSHL_OK);
  CHECK(s2.imu[15].tick == 1234 && s2.imu[15].accel_mps2[2] == 9.81f && s2.gps.lon_deg == -122.375);
  buf[30] ^= 1;
  CHECK(qshl_parse_state(buf, n, &s2) == QSHL_ERR_CRC);
  return failures == 0 ? 0 : 1;
}

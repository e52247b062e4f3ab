/*
 * The Dany foot-sensor board's side of its wire format (docs/hardware.md), in portable
 * C99 with no heap and no global state: the board firmware calls dany_board_is_request()
 * on the bytes it receives and answers each request with dany_board_frame().
 *
 * Frame (40 bytes, little-endian): A5 5A, version 1, flags (bit 0: IMU valid, bit 1: an
 * ADC channel saturated), u16 sequence number, six u16 ADC codes, five f32 (roll, pitch
 * [rad], gyro x, y, z [rad/s]), CRC-16/CCITT-FALSE of the first 38 bytes.
 * Request (6 bytes): A5 5A 01 00 and its CRC-16/CCITT-FALSE.
 */
#ifndef DANY_BOARD_H
#define DANY_BOARD_H

#include <stddef.h>
#include <stdint.h>

#define DANY_BOARD_FRAME_LEN 40u
#define DANY_BOARD_REQUEST_LEN 6u
#define DANY_BOARD_CHANNELS 6u
#define DANY_BOARD_FLAG_IMU 1u
#define DANY_BOARD_FLAG_SATURATED 2u

/* CRC-16/CCITT-FALSE (polynomial 0x1021, initial 0xFFFF, not reflected). */
uint16_t dany_board_crc16(const uint8_t *bytes, size_t n);

/* 1 if bytes[0..6] are the host's request for a frame, else 0. */
int dany_board_is_request(const uint8_t *bytes, size_t n);

/* Writes one frame into out[40]. imu is roll, pitch, gyro x, y, z, or NULL (no IMU:
   the flag is cleared and the fields are zero). */
void dany_board_frame(uint16_t seq, const uint16_t codes[DANY_BOARD_CHANNELS], uint8_t flags,
                      const float *imu, uint8_t out[DANY_BOARD_FRAME_LEN]);

#endif

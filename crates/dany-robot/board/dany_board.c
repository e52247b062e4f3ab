#include "dany_board.h"

#include <string.h>

uint16_t dany_board_crc16(const uint8_t *bytes, size_t n) {
    uint16_t crc = 0xFFFFu;
    for (size_t i = 0; i < n; i++) {
        crc ^= (uint16_t)((uint16_t)bytes[i] << 8);
        for (int b = 0; b < 8; b++) {
            crc = (crc & 0x8000u) ? (uint16_t)((crc << 1) ^ 0x1021u) : (uint16_t)(crc << 1);
        }
    }
    return crc;
}

int dany_board_is_request(const uint8_t *bytes, size_t n) {
    static const uint8_t body[4] = {0xA5u, 0x5Au, 0x01u, 0x00u};
    if (bytes == NULL || n < DANY_BOARD_REQUEST_LEN || memcmp(bytes, body, 4) != 0) {
        return 0;
    }
    uint16_t crc = dany_board_crc16(bytes, 4);
    return bytes[4] == (uint8_t)(crc & 0xFFu) && bytes[5] == (uint8_t)(crc >> 8);
}

static void put_u16(uint8_t *p, uint16_t v) {
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static void put_f32(uint8_t *p, float v) {
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    for (int i = 0; i < 4; i++) {
        p[i] = (uint8_t)(u >> (8 * i));
    }
}

void dany_board_frame(uint16_t seq, const uint16_t codes[DANY_BOARD_CHANNELS], uint8_t flags,
                      const float *imu, uint8_t out[DANY_BOARD_FRAME_LEN]) {
    out[0] = 0xA5u;
    out[1] = 0x5Au;
    out[2] = 1u;
    out[3] = imu ? (uint8_t)(flags | DANY_BOARD_FLAG_IMU) : (uint8_t)(flags & ~DANY_BOARD_FLAG_IMU);
    put_u16(out + 4, seq);
    for (unsigned i = 0; i < DANY_BOARD_CHANNELS; i++) {
        put_u16(out + 6 + 2 * i, codes[i]);
    }
    for (unsigned i = 0; i < 5; i++) {
        put_f32(out + 18 + 4 * i, imu ? imu[i] : 0.0f);
    }
    put_u16(out + 38, dany_board_crc16(out, 38));
}

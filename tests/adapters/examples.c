/* The adapter tests' example packets per adapter and the frames they give (examples.h).
 * The node packet is computed independently of the C encoder (docs/node-protocol.md). */
#include <stddef.h>
#include <stdint.h>

#include "examples.h"

#define U(a, fr)                                                                                             \
    {                                                                                                        \
        a, sizeof(a), fr                                                                                     \
    } /* binary packet */
#define S(a, fr)                                                                                             \
    {                                                                                                        \
        a, sizeof(a) - 1, fr                                                                                 \
    } /* text line (without the string's NUL) */

/* ---- nrf ---- */
static const uint8_t nrf1[] =
    "received: 49a85d41a5fffff4110f10270000369756e65619d09428a04b301951821db234460aa5ec4ff506631e"
    "f8adb22674683700 power: -39 lqi: 220 time: 15822687\r\n";
static const uint8_t nrf2[] = "received: 02005d0000 power: -40 lqi: 100 time: 15823000\r\n";
static const uint8_t nrf3[] =
    "uart:~$ received: 41885d3412ffff010068690000 power: -60 lqi: 105 time: 15900000\r\n";
static const unit_t nrf_u[] = {S(nrf1, 1), S(nrf2, 0), S(nrf3, 1)};
/* clang-format off */
static const trka_frame_t nrf_want[] = {
    {.tag = 0x11F4, .tag_mode = 16, .seq = 0x5D, .has_seq = 1, .rssi_dbm = -39, .lqi = 220,
     .has_lqi = 1, .t = 15822687, .t_kind = TRKA_T_DEVICE, .pan = 0xA541, .has_pan = 1},
    {.tag = 0x0001, .tag_mode = 16, .seq = 0x5D, .has_seq = 1, .rssi_dbm = -60, .lqi = 105,
     .has_lqi = 1, .t = 15900000, .t_kind = TRKA_T_DEVICE, .pan = 0x1234, .has_pan = 1},
};
/* clang-format on */

/* ---- sensniff ---- */
static const uint8_t sn1[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x00, 0x00, 0x0D, 0x41, 0x88, 0x5D,
                              0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69, 0xC4, 0xE9};
static const uint8_t sn2[] = {'S',  'n',  'i',  'f',  0x0D, 0x41, 0x88, 0x5E, 0x34,
                              0x12, 0xFF, 0xFF, 0x02, 0x00, 0x68, 0x69, 0xB0, 0x85};
static const uint8_t sn3[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x01, 0x00, 0x01, 0x0F};
static const uint8_t sn4[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x00, 0x00, 0x11, 0x41, 0xC8, 0x07, 0x34, 0x12,
                              0xFF, 0xFF, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, 0x00, 0xBA, 0xFF};
static const unit_t sn_u[] = {U(sn1, 1), U(sn2, 1), U(sn3, 0), U(sn4, 1)};
/* clang-format off */
static const trka_frame_t sn_want[] = {
    {.tag = 0x0001, .tag_mode = 16, .seq = 0x5D, .has_seq = 1, .rssi_dbm = -60, .lqi = 105,
     .has_lqi = 1, .pan = 0x1234, .has_pan = 1},
    {.tag = 0x0002, .tag_mode = 16, .seq = 0x5E, .has_seq = 1, .rssi_dbm = -80, .lqi = 5,
     .has_lqi = 1, .pan = 0x1234, .has_pan = 1},
    {.tag = 0x0011223344556677u, .tag_mode = 64, .seq = 0x07, .has_seq = 1, .rssi_dbm = -70,
     .lqi = 127, .has_lqi = 1, .pan = 0x1234, .has_pan = 1, .channel = 15, .has_channel = 1},
};
/* clang-format on */

/* ---- ti ---- */
static const uint8_t ti1[] = {0x40, 0x53, 0x80, 0x01, 0x00, 0x00, 0x81, 0x40, 0x45};
const uint8_t ti2[] = {0x40, 0x53, 0xC0, 0x16, 0x00, 0x00, 0x01, 0x02, 0x03, 0x04,
                       0x05, 0x0D, 0x41, 0x88, 0x5D, 0x34, 0x12, 0xFF, 0xFF, 0x01,
                       0x00, 0x68, 0x69, 0xD3, 0x7F, 0xC4, 0x80, 0x40, 0x45};
static const uint8_t ti3[] = {0x40, 0x53, 0x40, 0x00, 0x00, 0x40, 0x40, 0x45}; /* ping */
static const uint8_t ti4[] = {0x40, 0x53, 0xC0, 0x3A, 0x00, 0x5F, 0x6F, 0xF1, 0x00, 0x00, 0x00, 0x31, 0x49,
                              0xA8, 0x5D, 0x41, 0xA5, 0xFF, 0xFF, 0xF4, 0x11, 0x0F, 0x10, 0x27, 0x00, 0x00,
                              0x36, 0x97, 0x56, 0xE6, 0x56, 0x19, 0xD0, 0x94, 0x28, 0xA0, 0x4B, 0x30, 0x19,
                              0x51, 0x82, 0x1D, 0xB2, 0x34, 0x46, 0x0A, 0xA5, 0xEC, 0x4F, 0xF5, 0x06, 0x63,
                              0x1E, 0xF8, 0xAD, 0xB2, 0x26, 0x74, 0x68, 0x9A, 0x8B, 0xD9, 0x80, 0x40, 0x45};
static const unit_t ti_u[] = {U(ti1, 0), U(ti2, 1), U(ti3, 0), U(ti4, 1)};
/* clang-format off */
static const trka_frame_t ti_want[] = {
    {.tag = 0x0001, .tag_mode = 16, .seq = 0x5D, .has_seq = 1, .rssi_dbm = -60,
     .t = 0x050403020100, .t_kind = TRKA_T_DEVICE, .pan = 0x1234, .has_pan = 1},
    {.tag = 0x11F4, .tag_mode = 16, .seq = 0x5D, .has_seq = 1, .rssi_dbm = -39, .t = 15822687,
     .t_kind = TRKA_T_DEVICE, .pan = 0xA541, .has_pan = 1},
};
/* clang-format on */

/* ---- xbee (API mode 1) and xbee2 (API mode 2) ---- */
const uint8_t xb1[] = {0x7E, 0x00, 0x0D, 0x81, 0x01, 0x02, 0x55, 0x00, 0x7B,
                       0x74, 0x65, 0x73, 0x74, 0x3D, 0x31, 0x7D, 0x00};
static const uint8_t xb2[] = {0x7E, 0x00, 0x0D, 0x80, 0x00, 0x11, 0x22, 0x33, 0x44,
                              0x55, 0x66, 0x77, 0x28, 0x00, 0x68, 0x69, 0xAA};
static const uint8_t xb3[] = {0x7E, 0x00, 0x02, 0x8A, 0x00, 0x75}; /* modem status */
static const unit_t xb_u[] = {U(xb1, 1), U(xb3, 0), U(xb2, 1)};
static const uint8_t xe1[] = {0x7E, 0x00, 0x0D, 0x81, 0x01, 0x02, 0x55, 0x00, 0x7B,
                              0x74, 0x65, 0x73, 0x74, 0x3D, 0x31, 0x7D, 0x5D, 0x00};
static const uint8_t xe2[] = {0x7E, 0x00, 0x0D, 0x80, 0x00, 0x7D, 0x31, 0x22, 0x33,
                              0x44, 0x55, 0x66, 0x77, 0x28, 0x00, 0x68, 0x69, 0xAA};
static const unit_t xe_u[] = {U(xe1, 1), U(xb3, 0), U(xe2, 1)};
/* clang-format off */
const trka_frame_t xb_want[] = {
    {.tag = 0x0102, .tag_mode = 16, .rssi_dbm = -85},
    {.tag = 0x0011223344556677u, .tag_mode = 64, .rssi_dbm = -40},
};
/* clang-format on */

/* ---- node (bytes computed independently, see docs/node-protocol.md) ---- */
const uint8_t nd1[] = {0xA5, 0x5A, 0x01, 0x28, 0x07, 0x00, 0x00, 0x00, 0x0F, 0x02, 0x00, 0x00,
                       0x0E, 0x5D, 0xC4, 0x69, 0x5F, 0x6F, 0xF1, 0x00, 0xF4, 0x11, 0x00, 0x00,
                       0x00, 0x00, 0x00, 0x00, 0x09, 0x12, 0xB8, 0x00, 0x00, 0x00, 0x00, 0x00,
                       0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, 0x00, 0xEE, 0xF9};
static const unit_t nd_u[] = {U(nd1, 2), U(nd1, 2)};
/* clang-format off */
const trka_frame_t nd_want[] = {
    {.ap = 7, .has_ap = 1, .tag = 0x11F4, .tag_mode = 16, .seq = 0x5D, .has_seq = 1,
     .rssi_dbm = -60, .lqi = 105, .has_lqi = 1, .t = 15822687, .t_kind = TRKA_T_DEVICE,
     .channel = 15, .has_channel = 1},
    {.ap = 7, .has_ap = 1, .tag = 0x0011223344556677u, .tag_mode = 64, .seq = 0x12,
     .has_seq = 1, .rssi_dbm = -72, .channel = 15, .has_channel = 1},
    {.ap = 7, .has_ap = 1, .tag = 0x11F4, .tag_mode = 16, .seq = 0x5D, .has_seq = 1,
     .rssi_dbm = -60, .lqi = 105, .has_lqi = 1, .t = 15822687, .t_kind = TRKA_T_DEVICE,
     .channel = 15, .has_channel = 1},
    {.ap = 7, .has_ap = 1, .tag = 0x0011223344556677u, .tag_mode = 64, .seq = 0x12,
     .has_seq = 1, .rssi_dbm = -72, .channel = 15, .has_channel = 1},
};
/* clang-format on */

/* ---- candump ---- */
static const uint8_t cd1[] = "(1700000000.123456) can0 481#F4115DC469\n";
static const uint8_t cd2[] = "(1700000000.223456) can0 0A825DC4#7766554433221100\n";
static const uint8_t cd3[] = "(1700000000.300000) can0 080#0102\n";
static const uint8_t cd4[] = "(1700000000.400000) can1 4C0#341207B0800B\n";
static const unit_t cd_u[] = {S(cd1, 1), S(cd2, 1), S(cd3, 0), S(cd4, 1)};
/* clang-format off */
static const trka_frame_t cd_want[] = {
    {.ap = 1, .has_ap = 1, .tag = 0x11F4, .tag_mode = 16, .seq = 0x5D, .has_seq = 1,
     .rssi_dbm = -60, .lqi = 105, .has_lqi = 1, .t = 1700000000123456, .t_kind = TRKA_T_UNIX},
    {.ap = 2, .has_ap = 1, .tag = 0x0011223344556677u, .tag_mode = 64, .seq = 0x5D,
     .has_seq = 1, .rssi_dbm = -60, .t = 1700000000223456, .t_kind = TRKA_T_UNIX},
    {.ap = 64, .has_ap = 1, .tag = 0x1234, .tag_mode = 16, .seq = 7, .has_seq = 1,
     .rssi_dbm = -80, .lqi = 128, .has_lqi = 1, .channel = 11, .has_channel = 1,
     .t = 1700000000400000, .t_kind = TRKA_T_UNIX},
};
/* clang-format on */

/* ---- csv ---- */
static const uint8_t cv1[] = "t,ap,tag,rssi,lqi,seq\r\n";
static const uint8_t cv2[] = "1700000000.5,3,0x11f4,-67.5,200,93\r\n";
static const uint8_t cv3[] = "1700000001,4,00:11:22:33:44:55:66:77,-80,,\r\n";
static const uint8_t cv4[] = "12.25,0x10,4660,-50.25,,7\r\n";
static const unit_t cv_u[] = {S(cv1, 0), S(cv2, 1), S(cv3, 1), S(cv4, 1)};
/* clang-format off */
static const trka_frame_t cv_want[] = {
    {.t = 1700000000500000, .t_kind = TRKA_T_UNIX, .ap = 3, .has_ap = 1, .tag = 0x11F4,
     .tag_mode = 16, .rssi_dbm = -67.5f, .lqi = 200, .has_lqi = 1, .seq = 93, .has_seq = 1},
    {.t = 1700000001000000, .t_kind = TRKA_T_UNIX, .ap = 4, .has_ap = 1,
     .tag = 0x0011223344556677u, .tag_mode = 64, .rssi_dbm = -80},
    {.t = 12250000, .t_kind = TRKA_T_DEVICE, .ap = 16, .has_ap = 1, .tag = 0x1234,
     .tag_mode = 16, .rssi_dbm = -50.25f, .seq = 7, .has_seq = 1},
};
/* clang-format on */

const char bin_garbage[] = "\x00\xff\x13\x40\x00\xc1\x1f\x00Sn\xa5\x00junk\r\n";

const acase_t cases[] = {
    {"nrf", nrf_u, N(nrf_u), nrf_want, N(nrf_want), 1, 8, 1, "uart:~$ noise\r\n"},
    {"sensniff", sn_u, N(sn_u), sn_want, N(sn_want), 1, 0, 0, bin_garbage},
    {"ti", ti_u, N(ti_u), ti_want, N(ti_want), 2, 0, 1, bin_garbage},
    {"xbee", xb_u, N(xb_u), xb_want, N(xb_want), 1, 0, 1, bin_garbage},
    {"xbee2", xe_u, N(xe_u), xb_want, N(xb_want), 1, 0, 1, bin_garbage},
    {"node", nd_u, N(nd_u), nd_want, N(nd_want), 0, 0, 1, bin_garbage},
    {"candump", cd_u, N(cd_u), cd_want, N(cd_want), 1, 0, 1, "# candump noise\r\n"},
    {"csv", cv_u, N(cv_u), cv_want, N(cv_want), 1, 0, 1, "# comment\r\n\r\n"},
};

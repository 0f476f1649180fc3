/* The BHI160B RAM patch as the build takes it from the user (mbot-bhi160b-patch): Bosch's file
 * as a C array (the stock MBot firmware's BHI160B_fw.h: `const uint8_t name[] = { 0x2a, ... };`)
 * or as the raw image (.fw), and made-up images for tests. */
#ifndef MBOT_TOOLS_BHI160B_IMAGE_H
#define MBOT_TOOLS_BHI160B_IMAGE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Reads the first initializer list of a C source text[0..n): everything up to the first '{' is
 * skipped, then integer literals 0..255 (decimal, 0x hex or 0 octal, optional u/U suffix)
 * separated by commas (a trailing comma allowed) up to '}'; C comments anywhere. Writes at most
 * cap bytes to out and their count to *len. On failure returns false with a message naming the
 * line in error[0..error_cap). */
bool mbot_c_array_parse(const char *text, size_t n, uint8_t *out, size_t cap, size_t *len, char *error,
                        size_t error_cap);

/* CRC-32 as zlib computes it (reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF).
 * The PIL's BHI160B model computes its upload CRC this way, so made-up patches carry it. The
 * real chip's algorithm is not public; the firmware never computes it. */
uint32_t mbot_crc32_zlib(const uint8_t *data, size_t n);

/* A made-up patch image of 16 + payload_bytes (a multiple of 4) bytes: magic 2A 65, flags for the
 * BHI160B ROM (DI03), payload from a seeded generator (xorshift32), CRC of the payload by
 * mbot_crc32_zlib, with one bit flipped if bad_crc. out must hold 16 + payload_bytes bytes. */
bool mbot_bhi160b_test_image(size_t payload_bytes, uint32_t seed, bool bad_crc, uint8_t *out);

#ifdef __cplusplus
}
#endif

#endif

#include "mbot_tools/bhi160b_image.h"

#include <stdio.h>

static void set_error(char *error, size_t cap, unsigned line, const char *what) {
  if (error != NULL && cap > 0u) snprintf(error, cap, "line %u: %s", line, what);
}

/* Skips blanks and comments from text[*at]; false on an unterminated comment. */
static bool skip_space(const char *text, size_t n, size_t *at, unsigned *line) {
  while (*at < n) {
    const char c = text[*at];
    if (c == '\n') {
      *line += 1u;
      *at += 1u;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      *at += 1u;
    } else if (c == '/' && *at + 1u < n && text[*at + 1u] == '/') {
      while (*at < n && text[*at] != '\n') *at += 1u;
    } else if (c == '/' && *at + 1u < n && text[*at + 1u] == '*') {
      *at += 2u;
      for (;;) {
        if (*at + 1u >= n) return false;
        if (text[*at] == '*' && text[*at + 1u] == '/') break;
        if (text[*at] == '\n') *line += 1u;
        *at += 1u;
      }
      *at += 2u;
    } else {
      return true;
    }
  }
  return true;
}

static int digit_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return 99;
}

bool mbot_c_array_parse(const char *text, size_t n, uint8_t *out, size_t cap, size_t *len, char *error,
                        size_t error_cap) {
  size_t at = 0u;
  unsigned line = 1u;
  *len = 0u;
  for (;;) { /* up to the first '{' outside comments */
    if (!skip_space(text, n, &at, &line)) {
      set_error(error, error_cap, line, "unterminated comment");
      return false;
    }
    if (at >= n) {
      set_error(error, error_cap, line, "no '{' starting an array initializer");
      return false;
    }
    if (text[at++] == '{') break;
  }
  for (;;) {
    if (!skip_space(text, n, &at, &line)) {
      set_error(error, error_cap, line, "unterminated comment");
      return false;
    }
    if (at >= n) {
      set_error(error, error_cap, line, "end of file before '}'");
      return false;
    }
    if (text[at] == '}') return true;
    unsigned base = 10u;
    if (text[at] == '0' && at + 1u < n && (text[at + 1u] == 'x' || text[at + 1u] == 'X')) {
      base = 16u;
      at += 2u;
    } else if (text[at] == '0') {
      base = 8u;
    }
    unsigned long value = 0u;
    size_t digits = 0u;
    while (at < n && digit_value(text[at]) < (int)base) {
      value = value * base + (unsigned long)digit_value(text[at]);
      if (value > 0xFFu) {
        set_error(error, error_cap, line, "value above 255");
        return false;
      }
      at += 1u;
      digits += 1u;
    }
    if (digits == 0u) {
      set_error(error, error_cap, line, "expected a byte value (e.g. 0x2a) or '}'");
      return false;
    }
    while (at < n && (text[at] == 'u' || text[at] == 'U')) at += 1u;
    if (*len >= cap) {
      set_error(error, error_cap, line, "more bytes than the buffer holds");
      return false;
    }
    out[(*len)++] = (uint8_t)value;
    if (!skip_space(text, n, &at, &line)) {
      set_error(error, error_cap, line, "unterminated comment");
      return false;
    }
    if (at >= n) {
      set_error(error, error_cap, line, "end of file before '}'");
      return false;
    }
    if (text[at] == ',') {
      at += 1u;
    } else if (text[at] != '}') {
      set_error(error, error_cap, line, "expected ',' or '}' after a byte value");
      return false;
    }
  }
}

uint32_t mbot_crc32_zlib(const uint8_t *data, size_t n) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0u; i < n; ++i) {
    crc ^= data[i];
    for (int b = 0; b < 8; ++b) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return ~crc;
}

bool mbot_bhi160b_test_image(size_t payload_bytes, uint32_t seed, bool bad_crc, uint8_t *out) {
  if (out == NULL || payload_bytes == 0u || payload_bytes % 4u != 0u) return false;
  uint32_t x = seed != 0u ? seed : 1u;
  for (size_t i = 0u; i < payload_bytes; ++i) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    out[16u + i] = (uint8_t)(x >> 24);
  }
  for (size_t i = 0u; i < 16u; ++i) out[i] = 0u;
  out[0] = 0x2Au;
  out[1] = 0x65u;
  out[3] = 0x18u; /* flags 0x1800: bits 12:11 = 3, the BHI160B's DI03 ROM */
  uint32_t crc = mbot_crc32_zlib(out + 16u, payload_bytes);
  if (bad_crc) crc ^= 0x00000100u;
  for (int i = 0; i < 4; ++i) out[4 + i] = (uint8_t)(crc >> (8 * i));
  return true;
}

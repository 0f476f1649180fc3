#include "mbot_protocol/parser.h"

#include <string.h>

#include "mbot_protocol/topics.h"

/* Byte positions within a candidate frame. */
enum {
  POS_SYNC0 = 0,
  POS_SYNC1 = 1,
  POS_LEN_LO = 2,
  POS_LEN_HI = 3,
  POS_LEN_CKSUM = 4,
  POS_TOPIC_LO = 5,
  POS_PAYLOAD = 7 /* == MBOT_FRAME_HEADER_BYTES */
};

typedef enum step_result { STEP_MORE, STEP_REJECT, STEP_FRAME } step_result_t;

void mbot_parser_init(mbot_parser_t *parser) {
  if (parser == NULL) return;
  memset(parser, 0, sizeof *parser);
}

/* Examines the candidate's byte at parser->scan, the pos-th byte of the candidate. */
static step_result_t step(mbot_parser_t *p, size_t pos) {
  const uint8_t *c = p->buf + p->start; /* the candidate */
  const uint8_t b = c[pos];
  if (pos == POS_SYNC0) return b == MBOT_FRAME_SYNC0 ? STEP_MORE : STEP_REJECT;
  if (pos == POS_SYNC1) return b == MBOT_FRAME_SYNC1 ? STEP_MORE : STEP_REJECT;
  if (pos < POS_LEN_CKSUM) return STEP_MORE;
  if (pos == POS_LEN_CKSUM) {
    if (b != mbot_frame_checksum(c + POS_LEN_LO, 2)) {
      ++p->stats.bad_length_checksum;
      return STEP_REJECT;
    }
    const size_t len = (size_t)c[POS_LEN_LO] | ((size_t)c[POS_LEN_HI] << 8);
    if (len > MBOT_FRAME_MAX_PAYLOAD_BYTES) {
      ++p->stats.oversize;
      return STEP_REJECT;
    }
    p->payload_len = len;
    p->sum = 0;
    return STEP_MORE;
  }
  if (pos < POS_PAYLOAD + p->payload_len) {
    p->sum = (uint8_t)(p->sum + b);
    return STEP_MORE;
  }
  const uint8_t expected = (uint8_t)(255u - p->sum);
  if (b != expected) {
    ++p->stats.bad_payload_checksum;
    return STEP_REJECT;
  }
  return STEP_FRAME;
}

bool mbot_parser_feed(mbot_parser_t *parser, const uint8_t *data, size_t len, size_t *consumed,
                      mbot_frame_view_t *frame) {
  if (consumed != NULL) *consumed = 0;
  if (parser == NULL || consumed == NULL || frame == NULL) return false;
  if (data == NULL) len = 0;
  mbot_parser_t *p = parser;

  p->start += p->release;
  p->release = 0;
  size_t used = 0;
  for (;;) {
    if (p->scan == p->end) {
      /* Nothing held is left to examine: take the next input byte. */
      if (used == len) break;
      if (p->start == p->end) {
        p->start = p->scan = p->end = 0;
      } else if (p->end == sizeof p->buf) {
        /* The candidate is shorter than its frame (else it would have completed or been
         * rejected), so it has at most MBOT_FRAME_MAX_BYTES - 1 bytes and fits after moving. */
        memmove(p->buf, p->buf + p->start, p->end - p->start);
        p->scan -= p->start;
        p->end -= p->start;
        p->start = 0;
      }
      p->buf[p->end++] = data[used++];
      ++p->stats.bytes_in;
    }
    switch (step(p, p->scan - p->start)) {
      case STEP_MORE: ++p->scan; break;
      case STEP_REJECT:
        /* Drop the candidate's first byte only; everything after it is examined again. */
        ++p->stats.skipped_bytes;
        ++p->start;
        p->scan = p->start;
        break;
      case STEP_FRAME: {
        const uint8_t *c = p->buf + p->start;
        frame->topic = (uint16_t)(c[POS_TOPIC_LO] | (c[POS_TOPIC_LO + 1] << 8));
        frame->payload_len = (uint16_t)p->payload_len;
        frame->payload = c + POS_PAYLOAD;
        ++p->stats.frames;
        if (!mbot_topic_is_known(frame->topic)) ++p->stats.unknown_topic;
        ++p->scan;
        p->release = p->scan - p->start;
        *consumed = used;
        return true;
      }
    }
  }
  *consumed = used;
  return false;
}

size_t mbot_parser_held_bytes(const mbot_parser_t *parser) {
  if (parser == NULL) return 0;
  return parser->end - parser->start - parser->release;
}

void mbot_parser_drop_held(mbot_parser_t *parser) {
  if (parser == NULL) return;
  parser->stats.skipped_bytes += (uint32_t)mbot_parser_held_bytes(parser);
  parser->start = parser->scan = parser->end = parser->release = 0;
}

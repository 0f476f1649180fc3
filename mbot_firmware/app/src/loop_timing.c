#include "mbot_app/loop_timing.h"

bool mbot_loop_schedule_start(mbot_loop_schedule_t *s, uint32_t period_us, uint64_t now_us) {
  if (period_us == 0u) return false;
  s->period_us = period_us;
  s->next_deadline_us = now_us + period_us;
  s->overruns = 0u;
  return true;
}

uint64_t mbot_loop_schedule_advance(mbot_loop_schedule_t *s, uint64_t now_us) {
  s->next_deadline_us += s->period_us;
  if (s->next_deadline_us <= now_us) {
    /* Late by at least one whole period: skip to the first deadline after now. */
    const uint64_t behind_us = now_us - s->next_deadline_us;
    const uint64_t skipped = behind_us / s->period_us + 1u;
    s->next_deadline_us += skipped * s->period_us;
    s->overruns += (uint32_t)skipped;
  }
  return s->next_deadline_us;
}

void mbot_exec_stats_reset(mbot_exec_stats_t *st) {
  st->last_cycles = 0u;
  st->max_cycles = 0u;
  st->sum_cycles = 0u;
  st->count = 0u;
}

void mbot_exec_stats_add(mbot_exec_stats_t *st, uint32_t cycles) {
  st->last_cycles = cycles;
  if (cycles > st->max_cycles) st->max_cycles = cycles;
  st->sum_cycles += cycles;
  st->count += 1u;
}

uint32_t mbot_exec_stats_mean(const mbot_exec_stats_t *st) {
  if (st->count == 0u) return 0u;
  return (uint32_t)(st->sum_cycles / st->count);
}

uint32_t mbot_down_counter24_elapsed(uint32_t start, uint32_t end) { return (start - end) & 0x00FFFFFFu; }

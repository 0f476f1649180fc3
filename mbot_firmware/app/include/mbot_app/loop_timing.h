/* Fixed-rate loop bookkeeping, independent of the timer hardware.
 *
 * Schedule: deadlines are absolute times on a monotonic microsecond clock, k * period after the
 * first one, so the loop rate does not drift with the time the loop body takes. If the loop
 * falls behind (a deadline is already past when the next one is computed), the missed periods
 * are counted as overruns and the schedule skips ahead to the first deadline still in the
 * future: a late loop never runs a burst of catch-up iterations.
 *
 * Execution time: cycles measured by the board (the Cortex-M0+ SysTick, a 24-bit down counter
 * at clk_sys) are folded into last / max / running sum, so the worst case seen since start-up
 * can be reported over the link. */
#ifndef MBOT_APP_LOOP_TIMING_H
#define MBOT_APP_LOOP_TIMING_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mbot_loop_schedule {
  uint32_t period_us;        /* > 0 */
  uint64_t next_deadline_us; /* absolute time of the next loop iteration */
  uint32_t overruns;         /* deadlines skipped because the loop was late */
} mbot_loop_schedule_t;

/* First deadline one period after now_us. Returns false (and leaves *s untouched) for a zero
 * period. */
bool mbot_loop_schedule_start(mbot_loop_schedule_t *s, uint32_t period_us, uint64_t now_us);

/* Call once per iteration, after the deadline fired: advances next_deadline_us by one period,
 * or by as many as needed to lie after now_us (counting each skipped one in overruns). Returns
 * the new deadline. */
uint64_t mbot_loop_schedule_advance(mbot_loop_schedule_t *s, uint64_t now_us);

typedef struct mbot_exec_stats {
  uint32_t last_cycles;
  uint32_t max_cycles; /* worst case since start-up (or the last reset) */
  uint64_t sum_cycles;
  uint32_t count; /* iterations measured */
} mbot_exec_stats_t;

void mbot_exec_stats_reset(mbot_exec_stats_t *st);
void mbot_exec_stats_add(mbot_exec_stats_t *st, uint32_t cycles);

/* Mean cycles per measured iteration, 0 before the first. */
uint32_t mbot_exec_stats_mean(const mbot_exec_stats_t *st);

/* Cycles elapsed between two reads of a 24-bit down counter (SysTick CVR), modulo 2^24: exact
 * while the interval is shorter than one counter period (2^24 cycles, 134 ms at 125 MHz). */
uint32_t mbot_down_counter24_elapsed(uint32_t start, uint32_t end);

#ifdef __cplusplus
}
#endif

#endif

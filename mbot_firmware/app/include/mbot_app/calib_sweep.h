/* Calibration mode: an open-loop PWM sweep of both wheels, measured with the encoders and fitted
 * with mbot_calib_fit_wheel (mbot_core/calibration.h), the same fit the simulator's calibration
 * experiment uses.
 *
 * Sequence (both wheels get the same duty at the same time; the robot must stand on the floor
 * with about 0.5 m of free space in front and behind):
 *   for k = 1 .. K (K = round(max_duty / duty_step)):
 *     duty +k*step: settle for settle_s, then measure for measure_s
 *     duty -k*step: settle for settle_s, then measure for measure_s
 *   then duty 0.
 * Forward and backward alternate at each magnitude, so the robot rocks about its start point
 * instead of driving away. A sample's speed is the encoder travel over the measure window
 * divided by the window's measured length (polarity applied by the encoder params).
 *
 * At the end each wheel is fitted; the sweep is DONE when both fits succeed and together pass
 * mbot_calibration_is_valid, FAILED otherwise (a wheel wired backwards turns against its command
 * and leaves too few usable samples). The board then stores a DONE result in FRAM. */
#ifndef MBOT_APP_CALIB_SWEEP_H
#define MBOT_APP_CALIB_SWEEP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "mbot_core/calibration.h"
#include "mbot_core/common.h"
#include "mbot_core/encoder.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MBOT_CALIB_SWEEP_MAX_SAMPLES 64u

typedef struct mbot_calib_sweep_params {
  float duty_step; /* in (0, 1] */
  float max_duty;  /* in [duty_step, 1]; 2 * round(max_duty / duty_step) <= MAX_SAMPLES */
  float settle_s;  /* > 0 */
  float measure_s; /* > 0 */
} mbot_calib_sweep_params_t;

/* duty_step 0.05, max_duty 0.8, settle 0.6 s, measure 0.5 s: 32 samples in 35.2 s. The settle is
 * ~6 motor time constants after each sign change (0.2 s left fits ~11% low in the simulator's
 * calibration experiment; 0.6 s: slopes within 1%, intercepts within 5%). */
mbot_calib_sweep_params_t mbot_calib_sweep_default_params(void);

typedef enum mbot_calib_sweep_state {
  MBOT_CALIB_SWEEP_IDLE = 0,
  MBOT_CALIB_SWEEP_RUNNING = 1,
  MBOT_CALIB_SWEEP_DONE = 2,   /* result valid */
  MBOT_CALIB_SWEEP_FAILED = 3, /* see left_status / right_status */
  MBOT_CALIB_SWEEP_ABORTED = 4
} mbot_calib_sweep_state_t;

typedef struct mbot_calib_sweep {
  mbot_calib_sweep_params_t params;
  mbot_calib_fit_params_t fit_params;
  mbot_encoder_params_t left_encoder;
  mbot_encoder_params_t right_encoder;
  mbot_calib_sweep_state_t state;
  size_t n_total; /* samples in the whole sweep */
  size_t n_done;  /* samples measured so far */
  bool measuring; /* false: settling */
  float phase_s;  /* time in the current settle or measure phase */
  int32_t start_left_ticks;
  int32_t start_right_ticks;
  float duty[MBOT_CALIB_SWEEP_MAX_SAMPLES];
  float left_mps[MBOT_CALIB_SWEEP_MAX_SAMPLES];
  float right_mps[MBOT_CALIB_SWEEP_MAX_SAMPLES];
  mbot_calibration_t result; /* meaningful when DONE */
  mbot_status_t left_status; /* fit status per wheel, MBOT_OK when that fit succeeded */
  mbot_status_t right_status;
} mbot_calib_sweep_t;

/* An IDLE sweep. */
void mbot_calib_sweep_init(mbot_calib_sweep_t *sweep);

/* Duty of sample k of a sweep with this step: +(k/2+1)*step for even k, -(k/2+1)*step for odd. */
float mbot_calib_sweep_duty_at(float duty_step, size_t k);

/* Starts a sweep (RUNNING) with the given parameters; refuses invalid params or encoder params
 * (MBOT_ERR_BAD_PARAM) and leaves the sweep as it was then. */
mbot_status_t mbot_calib_sweep_start(mbot_calib_sweep_t *sweep, const mbot_calib_sweep_params_t *params,
                                     const mbot_calib_fit_params_t *fit_params,
                                     const mbot_encoder_params_t *left_encoder,
                                     const mbot_encoder_params_t *right_encoder);

/* Stops a RUNNING sweep (ABORTED); no effect otherwise. */
void mbot_calib_sweep_abort(mbot_calib_sweep_t *sweep);

/* One loop iteration while RUNNING: the raw encoder counters now and the time since the last
 * call. Writes the duty both wheels must get until the next call (0 unless RUNNING, and 0 once
 * the sweep ends in this call) and returns the state after this call. A non-finite or
 * non-positive dt is ignored (duty of the current sample kept, no time passes). */
mbot_calib_sweep_state_t mbot_calib_sweep_step(mbot_calib_sweep_t *sweep, int32_t left_ticks, int32_t right_ticks,
                                               float dt_s, float *duty);

#ifdef __cplusplus
}
#endif

#endif

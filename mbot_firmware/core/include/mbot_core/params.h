/* MBot Classic geometry and the defaults of the ROB 550 BotLab course report, in one place.
 *
 * Every *_default_params() function of the core is built from these values; nothing else in the
 * core hard-codes a robot number. Units are in each name's suffix or comment. */
#ifndef MBOT_CORE_PARAMS_H
#define MBOT_CORE_PARAMS_H

#ifdef __cplusplus
extern "C" {
#endif

/* ---- MBot Classic geometry (public MBot firmware / course notes) ---- */
#define MBOT_CLASSIC_WHEEL_RADIUS_M 0.04183f
/* "Wheel base radius": robot centre to each wheel's contact line. */
#define MBOT_CLASSIC_WHEEL_BASE_RADIUS_M 0.07786f
/* Track width b between the two wheels' contact points, used by odometry and kinematics. */
#define MBOT_CLASSIC_WHEEL_BASE_M (2.0f * MBOT_CLASSIC_WHEEL_BASE_RADIUS_M)
#define MBOT_CLASSIC_GEAR_RATIO 78
/* Encoder counts per motor revolution; 20 for the MBot Classic encoder (others have up to 48). */
#define MBOT_CLASSIC_ENCODER_COUNTS_PER_MOTOR_REV 20
#define MBOT_CLASSIC_TICKS_PER_WHEEL_REV (MBOT_CLASSIC_GEAR_RATIO * MBOT_CLASSIC_ENCODER_COUNTS_PER_MOTOR_REV)

/* ---- Open-loop calibration (report) ----
 * Convention: wheel speed [m/s] = slope [m/s per unit duty] * duty + intercept [m/s].
 * The report's forward fits cross zero speed at duty = -intercept/slope ~= 0.07: the deadband.
 * Backward defaults mirror the forward fit (same slope, intercept negated). */
#define MBOT_CALIB_LEFT_FWD_SLOPE 0.9977f
#define MBOT_CALIB_LEFT_FWD_INTERCEPT_MPS (-0.07f)
#define MBOT_CALIB_RIGHT_FWD_SLOPE 0.97f
#define MBOT_CALIB_RIGHT_FWD_INTERCEPT_MPS (-0.0633f)

/* Plausibility limits for a calibration to be accepted (mbot_calibration_is_valid). */
#define MBOT_CALIB_SLOPE_MIN 0.1f         /* m/s per unit duty */
#define MBOT_CALIB_SLOPE_MAX 10.0f        /* m/s per unit duty */
#define MBOT_CALIB_DEADBAND_MAX_DUTY 0.5f /* largest accepted |zero-speed duty| */
/* A fit may put its zero crossing slightly on the wrong side of duty 0 (no deadband + noise);
 * accept that up to this much duty. */
#define MBOT_CALIB_DEADBAND_TOL_DUTY 0.02f

/* Sweep-fit exclusion rule (mbot_calib_fit_default_params): keep a sample only if
 * MIN_ABS_DUTY <= |duty| <= TOP_FRACTION * (largest |duty| of that direction in the sweep) and
 * the wheel turned in the commanded direction at >= MIN_ABS_SPEED. */
#define MBOT_CALIB_FIT_MIN_ABS_DUTY 0.10f
#define MBOT_CALIB_FIT_MIN_ABS_SPEED_MPS 0.01f
#define MBOT_CALIB_FIT_TOP_FRACTION 0.9f
#define MBOT_CALIB_FIT_MIN_SAMPLES 3u

/* ---- Wheel speed controller (report) ---- */
#define MBOT_WHEEL_KP 1.0f /* duty per (m/s) of speed error */
#define MBOT_WHEEL_KI 0.0f /* duty per (m) of integrated speed error; the report uses none */
#define MBOT_WHEEL_KD 0.4f /* duty per (m/s^2) of speed-error rate */
#define MBOT_WHEEL_SETPOINT_CUTOFF_HZ 10.0f
#define MBOT_WHEEL_DERIVATIVE_CUTOFF_HZ 10.0f
#define MBOT_WHEEL_SPEED_CUTOFF_HZ 10.0f
#define MBOT_WHEEL_DUTY_LIMIT 0.85f            /* |duty| output bound */
#define MBOT_WHEEL_SPEED_INPUT_LIMIT_MPS 10.0f /* inputs are clamped to +-this (robot max ~1) */
/* A zero setpoint snaps the filtered setpoint to exactly 0 once it is within this band, so a
 * stop command ends in zero feedforward duty instead of a duty parked at the deadband edge. */
#define MBOT_WHEEL_STOP_SNAP_MPS 0.005f

/* ---- Gyrodometry (Borenstein & Feng 1996) ----
 * Per update (100 Hz loop), |gyro - odometry| heading change. Chosen by measurement (simulator
 * experiment 4, sim/experiments/gyrodometry_experiment.hpp): normal driving differs by at most
 * ~2.3 mrad per update (encoder quantisation), a wheel spinning free at 0.25 m/s by ~16 mrad.
 * The report's 0.109 rad would need 1.7 m/s of slip per 10 ms update and never fires at 100 Hz;
 * it is kept as MBOT_GYRODOMETRY_REPORT_THRESHOLD_RAD for comparison. */
#define MBOT_GYRODOMETRY_THRESHOLD_RAD 0.005f
#define MBOT_GYRODOMETRY_REPORT_THRESHOLD_RAD 0.109f
/* Both wheels moved less than this in an update -> stationary, gyro ignored (0.6 tick). */
#define MBOT_GYRODOMETRY_MIN_MOTION_M 1.0e-4f

/* ---- Command watchdog ---- */
#define MBOT_COMMAND_TIMEOUT_US 500000u

#ifdef __cplusplus
}
#endif

#endif

/*
 * Names and layouts of the standard per-vehicle bus signals. Marine convention
 * throughout: world NED, body FRD at the body origin, SI units, radians.
 *
 *  signal        size  written by                 meaning
 *  "state"        12   host, before phase 1       true state: x y z roll pitch yaw u v w p q r
 *  "state_meas"   12   sensors (host copies       what controllers read; same layout
 *                       "state" if no sensor)
 *  "ref"          12   guidance                   references, same layout as state
 *  "ref_dot"      12   guidance                   time derivatives of "ref"
 *  "tau"           6   host, from controllers'    commanded body wrench X Y Z K M N (N, N m)
 *                       owned DOFs
 *  "wrench"        6   actuators, environment     sum of the external body wrench acting now;
 *                                                 the host zeroes it before phase 5 and, if the
 *                                                 vehicle has no actuator, adds "tau" itself
 *  "added_mass"   36   environment (configure)    M_A, row-major, added to M_RB in the
 *                                                 host's 6x6 acceleration solve
 *  "current"       6   environment                fluid velocity at the vehicle, body FRD
 *                                                 (u v w p q r); nu_r = nu - current
 *  "accel"         6   host, after the solve      nu_dot of the last step (body FRD)
 *  "potential_energy" 1 environment (optional)    J: the potential the publishers' forces derive
 *                                                 from (restoring: weight and buoyancy); the host
 *                                                 zeroes it before phase 6 and each publisher ADDS
 *                                                 its own. The energy ledger counts its change
 *                                                 instead of the publishers' work.
 */
#ifndef FATHOM_SIGNALS_H_
#define FATHOM_SIGNALS_H_

#define FATHOM_SIG_STATE "state"
#define FATHOM_SIG_STATE_MEAS "state_meas"
#define FATHOM_SIG_REF "ref"
#define FATHOM_SIG_REF_DOT "ref_dot"
#define FATHOM_SIG_TAU "tau"
#define FATHOM_SIG_WRENCH "wrench"
#define FATHOM_SIG_ADDED_MASS "added_mass"
#define FATHOM_SIG_CURRENT "current"
#define FATHOM_SIG_ACCEL "accel"
#define FATHOM_SIG_POTENTIAL "potential_energy"

#define FATHOM_STATE_SIZE 12

/* Indices into a state-layout signal. */
enum {
  FATHOM_X = 0, FATHOM_Y, FATHOM_Z, FATHOM_ROLL, FATHOM_PITCH, FATHOM_YAW,
  FATHOM_U, FATHOM_V, FATHOM_W, FATHOM_P, FATHOM_Q, FATHOM_R
};

/* Indices into a wrench-layout signal. */
enum { FATHOM_TX = 0, FATHOM_TY, FATHOM_TZ, FATHOM_TK, FATHOM_TM, FATHOM_TN };

#endif /* FATHOM_SIGNALS_H_ */

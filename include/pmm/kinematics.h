/* pmm/kinematics.h: the model's motion in ship axes from the mechanism's
 * measured motion, and the rigid-body (inertia) forces of the model.
 *
 * The mechanism moves the model along the tank at carriage speed U(t) with a
 * lateral (sway) position y0(t), + to starboard, and a heading psi(t), + bow
 * to starboard, all earth-fixed. In ship axes (x forward, y to starboard,
 * origin at midship on the centreline):
 *     u = U cos psi + y0' sin psi,    v = -U sin psi + y0' cos psi,    r = psi'
 * and u., v., r. are the time derivatives of these components. The drift
 * angle is beta = atan2(-v, u) (so a static yaw angle psi gives beta = psi).
 *
 * The model's own inertia (rigid-body dynamics about the origin, G at xG):
 *     X_rb = m (u. - v r - xG r^2)
 *     Y_rb = m (v. + u r + xG r.)
 *     N_rb = Iz r. + m xG (v. + u r)
 * A dynamometer between mechanism and model measures F_hydro - F_rb; pmm
 * removes the inertia by adding F_rb back (docs/harmonics.md). */
#ifndef PMM_KINEMATICS_H
#define PMM_KINEMATICS_H

#include <pmm/campaign.h>
#include <pmm/harmonics.h>
#include <pmm/term.h>

/* The fitted motion of one dynamic run: each signal is either a Fourier
 * series (has_* set) or a constant. Times in s, SI units. */
typedef struct pmm_motion {
	int has_sway, has_yaw, has_speed;
	pmm_fourier sway;    /* y0(t), m */
	pmm_fourier yaw;     /* psi(t), rad */
	pmm_fourier speed;   /* U(t), m/s */
	double sway_const, yaw_const, speed_const;
	/* A steady turn (rotating arm, mode H), rad/s, 0 otherwise: the arm
	 * turns the model's path at this rate while the heading keeps the
	 * angle yaw_const to it, so u and v stay constant in ship axes and
	 * r = yaw_rate_const (+ the yaw signal's rate). With this r the rigid-
	 * body forces below are the steady turn's centripetal ones:
	 * X_rb = -m (v r + xG r^2), Y_rb = m u r, N_rb = m xG u r. */
	double yaw_rate_const;
} pmm_motion;

/* Ship-axis kinematics at one instant, SI. */
typedef struct pmm_kin {
	double u, v, r;      /* m/s, m/s, rad/s */
	double ud, vd, rd;   /* m/s^2, m/s^2, rad/s^2 */
	double psi;          /* rad */
} pmm_kin;

/* Evaluates the motion at time t. */
void pmm_kinematics_at(const pmm_motion *m, double t, pmm_kin *k);

/* The prime-system state (pmm/term.h) of motion m at time t, for a run of
 * mean carriage speed U (m/s) and a model of length lpp (m) at rudder angle
 * delta (rad) and propulsion ratio eta: u is the term algebra's surge
 * perturbation u/U - 1, v' = v/U, r' = r L/U, u.' = u. L/U^2, v.' = v. L/U^2,
 * r.' = r. L^2/U^2. The one state of an instant that the run analysis, the
 * design rows and the campaign fit share. */
void pmm_kinematics_state(const pmm_motion *m, double t, double U, double lpp, double delta, double eta,
			  pmm_state *s);

/* The same with the phase given: c1, s1 = cos, sin of omega (t - t0) for the
 * omega and t0 that every fitted signal of m shares (a caller stepping
 * through evenly spaced samples rotates them instead of calling cos and sin
 * per sample). The signals must share omega and t0; pmm_kinematics_at is the
 * general form. */
void pmm_kinematics_at_phase(const pmm_motion *m, double c1, double s1, pmm_kin *k);

/* The rigid-body forces of the model for kinematics k (see above). */
void pmm_kinematics_rigid_body(const pmm_ship *ship, const pmm_kin *k, double *x, double *y, double *n);

/* Converts the Fourier series of a velocity into that of its position
 * (integration term by term; the mean position is set to 0 and the mean
 * velocity, which would make the position grow, is returned in *drift). */
void pmm_kinematics_integrate(const pmm_fourier *vel, pmm_fourier *pos, double *drift);

#endif

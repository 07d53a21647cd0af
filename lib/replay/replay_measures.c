/* Standard measures from histories (a replayed record that starts from a
 * straight approach): the turning circle's advance, transfer, tactical
 * diameter and times to 90 and 180 deg; the zig-zag's overshoots and times
 * to check yaw. The same computation on the measured and on the predicted
 * history, with the record's own rudder orders as executes, so that the two
 * are comparable; crossings are interpolated linearly between samples. */
#include <pmm/replay.h>
#include "replay_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct hist {
	size_t n;
	const double *t, *psi, *x, *y, *delta, *r; /* r may be NULL */
} hist;

static double at(const double *v, size_t i, double w)
{
	return v[i] + w * (v[i + 1] - v[i]);
}

/* The first crossing of level by side * (psi - psi0) after sample i0; the
 * fractional position in *i, *w. 0 if found. */
static int cross(const hist *h, size_t i0, double level, double side, size_t *i, double *w)
{
	for (size_t k = i0; k + 1 < h->n; k++) {
		double a = side * (h->psi[k] - h->psi[0]) - level, b = side * (h->psi[k + 1] - h->psi[0]) - level;
		if (a < 0.0 && b >= 0.0) {
			*i = k;
			*w = a / (a - b);
			return 0;
		}
	}
	return -1;
}

static const char *const os_name[8] = { "overshoot 1", "overshoot 2", "overshoot 3", "overshoot 4",
					"overshoot 5", "overshoot 6", "overshoot 7", "overshoot 8" };
static const char *const chk_name[8] = { "time to check yaw 1", "time to check yaw 2", "time to check yaw 3",
					 "time to check yaw 4", "time to check yaw 5", "time to check yaw 6",
					 "time to check yaw 7", "time to check yaw 8" };

static void put(pmm_sim_measure *m, size_t *n, const char *name, double v, const char *unit)
{
	if (*n >= PMM_SIM_MAX_MEASURES)
		return;
	m[*n] = (pmm_sim_measure){ name, v, unit, !strcmp(unit, "m"), 0 };
	(*n)++;
}

static void turn(const hist *h, double side, pmm_sim_measure *m, size_t *n)
{
	const double c = cos(h->psi[0]), s = sin(h->psi[0]);
	size_t i;
	double w;
	if (!h->x) {
		/* without a track only the times */
		if (!cross(h, 0, M_PI / 2, side, &i, &w))
			put(m, n, "time to 90 deg", at(h->t, i, w) - h->t[0], "s");
		if (!cross(h, 0, M_PI, side, &i, &w))
			put(m, n, "time to 180 deg", at(h->t, i, w) - h->t[0], "s");
		return;
	}
	if (!cross(h, 0, M_PI / 2, side, &i, &w)) {
		double dx = at(h->x, i, w) - h->x[0], dy = at(h->y, i, w) - h->y[0];
		put(m, n, "advance", c * dx + s * dy, "m");
		put(m, n, "transfer", side * (-s * dx + c * dy), "m");
		put(m, n, "time to 90 deg", at(h->t, i, w) - h->t[0], "s");
	}
	if (!cross(h, 0, M_PI, side, &i, &w)) {
		double dx = at(h->x, i, w) - h->x[0], dy = at(h->y, i, w) - h->y[0];
		put(m, n, "tactical diameter", side * (-s * dx + c * dy), "m");
		put(m, n, "time to 180 deg", at(h->t, i, w) - h->t[0], "s");
	}
}

/* Zig-zag: reversal k at sample rev[k]; the overshoot is the heading's
 * extreme after it (before the next reversal) beyond its heading. */
static void zigzag(const hist *h, const size_t *rev, size_t nrev, pmm_sim_measure *m, size_t *n)
{
	for (size_t k = 0; k < nrev && k < 8; k++) {
		size_t a = rev[k], b = k + 1 < nrev ? rev[k + 1] : h->n;
		double dir = h->psi[a] > h->psi[0] ? 1.0 : -1.0; /* the swing being checked */
		size_t best = a;
		for (size_t i = a; i < b; i++)
			if (dir * (h->psi[i] - h->psi[best]) > 0.0)
				best = i;
		if (best == b - 1 && b == h->n) {
			/* the record ends there: an extreme only if the yaw rate is 0 */
			double rmax = 0.0;
			for (size_t i = 0; h->r && i < h->n; i++)
				rmax = fmax(rmax, fabs(h->r[i]));
			if (!h->r || !(fabs(h->r[best]) <= 1e-3 * rmax))
				break; /* not checked within the record */
		}
		put(m, n, os_name[k], dir * (h->psi[best] - h->psi[a]) * 180.0 / M_PI, "deg");
		put(m, n, chk_name[k], h->t[best] - h->t[a], "s");
	}
}

void sim_replay_measures(const pmm_record *rec, pmm_replay *out)
{
	size_t N = out->n;
	out->nmeasure = 0;
	out->kind[0] = '\0';
	const double *d = rec->ch[PMM_REC_RUDDER];
	const double small = 0.5 * M_PI / 180.0;
	if (N < 3 || fabs(d[0]) > small)
		return; /* not from a straight approach */
	/* the rudder orders: first departure from amidships, then sign changes */
	size_t first = N, rev[16], nrev = 0;
	for (size_t i = 0; i < N; i++)
		if (fabs(d[i]) > small) {
			first = i;
			break;
		}
	if (first == N)
		return;
	double sgn = d[first] > 0 ? 1.0 : -1.0;
	for (size_t i = first; i < N && nrev < 16; i++)
		if (d[i] * sgn < -small) {
			/* the reversal started where the rudder left its hold */
			size_t j = i - 1;
			while (j > first && sgn * (d[j - 1] - d[j]) > 0.0)
				j--;
			rev[nrev++] = j;
			sgn = -sgn;
		}
	double *buf = malloc(4 * N * sizeof *buf);
	if (!buf)
		return;
	double *ppsi = buf, *px = buf + N, *py = buf + 2 * N, *pr = buf + 3 * N;
	for (size_t i = 0; i < N; i++) {
		ppsi[i] = out->pred[i].psi;
		px[i] = out->pred[i].x;
		py[i] = out->pred[i].y;
		pr[i] = out->pred[i].r;
	}
	hist hp = { N, rec->ch[PMM_REC_TIME], ppsi, px, py, d, pr };
	hist hm = { N, rec->ch[PMM_REC_TIME], rec->ch[PMM_REC_PSI], rec->ch[PMM_REC_X], rec->ch[PMM_REC_Y], d,
		    rec->ch[PMM_REC_R] };
	/* the side of the turn: the model's rudder sign that turns the ship
	 * that way is found from the predicted heading, not assumed */
	double side = out->pred[N - 1].psi >= out->pred[0].psi ? 1.0 : -1.0;
	size_t np = 0, nm = 0;
	if (nrev >= 1) {
		snprintf(out->kind, sizeof out->kind, "zigzag %s first",
			 out->pred[rev[0]].psi >= out->pred[0].psi ? "starboard" : "port");
		zigzag(&hp, rev, nrev, out->predicted, &np);
		if (hm.psi)
			zigzag(&hm, rev, nrev, out->measured, &nm);
	} else {
		snprintf(out->kind, sizeof out->kind, "turn");
		turn(&hp, side, out->predicted, &np);
		if (hm.psi)
			turn(&hm, side, out->measured, &nm);
	}
	/* the measured value of each predicted measure (NaN when the measured
	 * history lacks it), in the predicted order */
	pmm_sim_measure mv[PMM_SIM_MAX_MEASURES];
	for (size_t i = 0; i < np; i++) {
		mv[i] = out->predicted[i];
		mv[i].value = NAN;
		for (size_t j = 0; j < nm; j++)
			if (!strcmp(out->measured[j].name, out->predicted[i].name))
				mv[i].value = out->measured[j].value;
	}
	memcpy(out->measured, mv, np * sizeof *mv);
	size_t k = np;
	out->nmeasure = k;
	free(buf);
}

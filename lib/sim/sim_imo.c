/* The IMO manoeuvring criteria (Resolution MSC.137(76), Standards for ship
 * manoeuvrability, with the explanatory notes MSC/Circ.1053): each criterion
 * is sailed with the ship at the given speed and compared with its limit;
 * the table says when the conditions the criteria assume (deep water, the
 * test speed) are not those of the simulation. */
#include "sim_private.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct imo_ctx {
	const pmm_sim_ship *ship;
	const pmm_sim_config *cfg;
	double speed, L, LV;
} imo_ctx;

static void row_set(pmm_sim_imo_row *row, const char *crit, double limit,
		    const char *unit)
{
	memset(row, 0, sizeof *row);
	row->criterion = crit;
	row->value = NAN;
	row->limit = limit;
	row->unit = unit;
	row->pass = -1;
}

/* The worst (largest) value of measure over both sides, in units of scale. */
static int worst(const imo_ctx *c, pmm_sim_manoeuvre *m, const char *measure,
		 double scale, pmm_sim_imo_row *row)
{
	pmm_sim_result res;
	pmm_sim_result_init(&res);
	double w = -INFINITY;
	int hard = PMM_OK;
	for (int side = 1; side >= -1; side -= 2) {
		m->side = side;
		int st = pmm_sim_run(c->ship, c->cfg, m, &res);
		double v = pmm_sim_result_get(&res, measure) / scale;
		if (st != PMM_OK || isnan(v)) {
			snprintf(row->note, sizeof row->note, "%s side: %.290s",
				 side > 0 ? "starboard" : "port",
				 res.message[0] ? res.message : pmm_error_string(st));
			if (st != PMM_EDIVERGE && st != PMM_EFAILED && st != PMM_OK)
				hard = st;
			w = NAN;
			break;
		}
		w = fmax(w, v);
	}
	pmm_sim_result_free(&res);
	row->value = w;
	if (!isnan(w))
		row->pass = w <= row->limit;
	return hard;
}

static double first_limit(double LV)
{
	return LV < 10.0 ? 10.0 : LV < 30.0 ? 5.0 + 0.5 * LV : 20.0;
}

static double second_limit(double LV)
{
	return LV < 10.0 ? 25.0 : LV < 30.0 ? 17.5 + 0.75 * LV : 40.0;
}

static int turning_rows(const imo_ctx *c, pmm_sim_imo_row *rows)
{
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, PMM_SIM_TURN);
	m.speed = c->speed;
	m.rudder = 35.0;
	m.heading_end = 180.0;
	row_set(&rows[0], "advance, 35 deg turn (worse side)", 4.5, "L");
	row_set(&rows[1], "tactical diameter, 35 deg turn (worse side)", 5.0, "L");
	int st = worst(c, &m, "advance", c->L, &rows[0]);
	if (!st)
		st = worst(c, &m, "tactical diameter", c->L, &rows[1]);
	return st;
}

static int zigzag_rows(const imo_ctx *c, pmm_sim_imo_row *rows)
{
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, PMM_SIM_ZIGZAG);
	m.speed = c->speed;
	m.rudder = m.psi = 10.0;
	m.overshoots = 2;
	row_set(&rows[0], "10/10 zig-zag, first overshoot (worse side)", first_limit(c->LV), "deg");
	row_set(&rows[1], "10/10 zig-zag, second overshoot (worse side)", second_limit(c->LV), "deg");
	row_set(&rows[2], "20/20 zig-zag, first overshoot (worse side)", 25.0, "deg");
	int st = worst(c, &m, "overshoot 1", 1.0, &rows[0]);
	if (!st)
		st = worst(c, &m, "overshoot 2", 1.0, &rows[1]);
	m.rudder = m.psi = 20.0;
	m.overshoots = 1;
	if (!st)
		st = worst(c, &m, "overshoot 1", 1.0, &rows[2]);
	char lv[64];
	snprintf(lv, sizeof lv, "L/V = %.1f s at full scale", c->LV);
	for (int i = 0; i < 2; i++)
		if (!rows[i].note[0])
			snprintf(rows[i].note, sizeof rows[i].note, "%s", lv);
	return st;
}

static int stopping_row(const imo_ctx *c, pmm_sim_imo_row *row)
{
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, PMM_SIM_STOP);
	m.speed = c->speed;
	row_set(row, "full astern stopping, track reach", 15.0, "L");
	pmm_sim_result res;
	pmm_sim_result_init(&res);
	int st = pmm_sim_run(c->ship, c->cfg, &m, &res);
	if (st == PMM_OK) {
		row->value = pmm_sim_result_get(&res, "track reach") / c->L;
		row->pass = row->value <= row->limit;
		snprintf(row->note, sizeof row->note,
			 "astern rate = approach rate reversed; %s",
			 res.astern_overlay ? "astern X block of the model used"
					    : "NO astern block in the model: ahead X coefficients");
		st = PMM_OK;
	} else {
		snprintf(row->note, sizeof row->note, "%.300s", res.message);
		if (st == PMM_EDIVERGE || st == PMM_EFAILED)
			st = PMM_OK;
	}
	pmm_sim_result_free(&res);
	return st;
}

static void conditions_text(const imo_ctx *c, char *buf, size_t size)
{
	const pmm_sim_ship_info *in = &c->ship->info;
	double V = c->speed * in->U0 * sqrt(in->scale) / PMM_SIM_KNOT;
	int n = 0;
	if (in->h_T < 4.0)
		n = snprintf(buf, size, "h/T = %g < 4: shallow water, the criteria are for deep water. ",
			     in->h_T);
	if (n < 0 || (size_t)n >= size)
		return;
	snprintf(buf + n, size - (size_t)n,
		 "Test speed %.2f kn (%g x the model's U0): the criteria ask for at least 90 %% of the "
		 "speed at 85 %% MCR, which the model file does not give.%s",
		 V, c->speed, in->scale_given ? "" : " No scale factor: model scale taken as full scale.");
}

int pmm_sim_imo(const pmm_sim_ship *s, const pmm_sim_config *cfg,
		double speed, pmm_sim_imo_row *rows, size_t *nrows,
		char *conditions, size_t size)
{
	if (!s || !cfg || !rows || !nrows || !(speed > 0.0))
		return PMM_EINVAL;
	imo_ctx c = { s, cfg, speed, 0.0, 0.0 };
	double lam = cfg->full_scale ? s->info.scale : 1.0;
	c.L = s->info.lpp * lam;
	c.LV = s->info.lpp * s->info.scale / (speed * s->info.U0 * sqrt(s->info.scale));
	*nrows = 0;
	int st = turning_rows(&c, rows);
	if (!st)
		st = zigzag_rows(&c, rows + 2);
	if (!st)
		st = stopping_row(&c, rows + 5);
	*nrows = 6;
	if (conditions && size)
		conditions_text(&c, conditions, size);
	return st;
}

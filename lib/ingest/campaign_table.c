/* The keys of a steady-force table row (X, Y, N with units, or the primed
 * X', Y', N'; sd_X ... and samples), read for the campaign reader. Kept
 * apart from lib/campaign.c so that the rules of a table row (one home:
 * which units, what may be mixed, what a row must hold) are read in one
 * place. docs/campaign-format.md, "Steady-force tables". */
#include "cfgvalue.h"
#include "runtable.h"

#include <pmm/mode.h>
#include <pmm/units.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const force_name[3] = {"X", "Y", "N"};

/* The force a key names (0 X, 1 Y, 2 N), whether it is primed and an sd;
 * -1 for `samples`, -2 for a key that is not a table key. */
static int parse_key(const char *key, int *primed, int *sd)
{
	*primed = *sd = 0;
	if (!strcmp(key, "samples"))
		return -1;
	if (!strncmp(key, "sd_", 3)) {
		*sd = 1;
		key += 3;
	}
	if (!key[0] || !strchr("XYN", key[0]) || (key[1] && strcmp(key + 1, "'")))
		return -2;
	*primed = key[1] == '\'';
	return (int)(strchr("XYN", key[0]) - "XYN");
}

int pmm_run_table_key(const char *key)
{
	int primed, sd;
	return parse_key(key, &primed, &sd) != -2;
}

static pmm_dimension force_quantity(int k)
{
	return k == 2 ? PMM_Q_MOMENT : PMM_Q_FORCE;
}

/* Says what a unit that is not of quantity q is, for the message. */
static void wrong_unit(const char *key, int k, int primed, const char *unit, char *msg, size_t msgsize)
{
	const char *other = NULL;
	for (int q = 0; q < PMM_Q_COUNT && !other; q++) {
		double f;
		if (q != PMM_Q_NONE && pmm_units_factor((pmm_dimension)q, unit, &f) == PMM_OK)
			other = pmm_units_dimension_name((pmm_dimension)q);
	}
	char list[160];
	if (primed) {
		snprintf(msg, msgsize, "%s is non-dimensional (the prime system): found the unit '%s'; give no unit, "
			 "or give the force in %s", key, unit, k == 2 ? "N [N*m]" : k ? "Y [N]" : "X [N]");
		return;
	}
	pmm_dimension q = force_quantity(k);
	if (other)
		snprintf(msg, msgsize, "'%s' is a unit of %s, not of %s: %s takes %s", unit, other,
			 pmm_units_dimension_name(q), key, pmm_units_list(q, list, sizeof list));
	else
		snprintf(msg, msgsize, "'%s' is not a unit of %s: %s takes %s", unit, pmm_units_dimension_name(q), key,
			 pmm_units_list(q, list, sizeof list));
}

/* The SI factor of unit for key (a force, a moment or, primed, none). */
static int unit_of(const char *key, int k, int primed, const char *unit, double *f, char *msg, size_t msgsize)
{
	if (primed) {
		if (pmm_units_factor(PMM_Q_NONE, unit, f) == PMM_OK)
			return 0;
	} else if (pmm_units_factor(force_quantity(k), unit, f) == PMM_OK) {
		return 0;
	}
	wrong_unit(key, k, primed, unit, msg, msgsize);
	return -1;
}

int pmm_run_table_header(const char *key, const char *unit, char *msg, size_t msgsize)
{
	int primed, sd;
	int k = parse_key(key, &primed, &sd);
	double f;
	if (k == -2 || !unit)
		return 0;
	if (k == -1) {
		if (pmm_units_factor(PMM_Q_NONE, unit, &f) == PMM_OK)
			return 0;
		snprintf(msg, msgsize, "samples is a count: found the unit '%s'; give no unit", unit);
		return -1;
	}
	return unit_of(key, k, primed, unit, &f, msg, msgsize);
}

int pmm_run_table_set(pmm_run *r, const char *key, const char *value, const char *unit, char *msg,
		      size_t msgsize)
{
	int primed, sd;
	int k = parse_key(key, &primed, &sd);
	if (k == -2)
		return -2;
	pmm_run_table *t = &r->table;
	char buf[256], *tok[3];
	int n = pmm_cfg_tokens(value, tok, 2, buf, sizeof buf);
	double v;
	if (n < 1 || (n == 2 && unit)) {
		snprintf(msg, msgsize, "expected a number%s, found '%s'", unit ? "" : " with an optional unit", value);
		return -1;
	}
	if (pmm_cfg_number(tok[0], &v, msg, msgsize) != 0)
		return -1;
	if (k == -1) {
		if (n == 2 || !(v >= 1) || v != floor(v) || v > 1e15) {
			snprintf(msg, msgsize, "expected the number of samples behind each mean (a whole number >= 1), "
				 "found '%s'", value);
			return -1;
		}
		t->samples = v;
		return 0;
	}
	const unsigned bit = 1u << k;
	const char *own = n == 2 ? tok[1] : unit;
	double f = 1.0;
	if (own && unit_of(key, k, primed, own, &f, msg, msgsize) != 0)
		return -1;
	if (!isfinite(v * f)) {
		snprintf(msg, msgsize, "'%s' is out of range in SI units", value);
		return -1;
	}
	if (sd) {
		if (!(v >= 0)) {
			snprintf(msg, msgsize, "a standard deviation is >= 0, found '%s'", value);
			return -1;
		}
		if (t->sd_given & bit) {
			snprintf(msg, msgsize, "the standard deviation of %s is given twice (sd_%s and sd_%s'): give one",
				 force_name[k], force_name[k], force_name[k]);
			return -1;
		}
		t->sd_given |= bit;
		t->sd_primed |= primed ? bit : 0;
		t->sd_unit |= own ? bit : 0;
		t->sd[k] = v * f;
		return 0;
	}
	if (t->given & bit) {
		snprintf(msg, msgsize, "both %s and %s' are given: give the %s dimensional (%s [%s]) or primed "
			 "(%s'), not both", force_name[k], force_name[k], k == 2 ? "moment" : "force", force_name[k],
			 k == 2 ? "N*m" : "N", force_name[k]);
		return -1;
	}
	t->given |= bit;
	t->primed |= primed ? bit : 0;
	t->force[k] = v * f;
	t->unit[k] = f;
	return 0;
}

int pmm_run_is_table(const pmm_run *r)
{
	return r && r->table.given && !r->file[0];
}

int pmm_run_table_finish(pmm_run *r, pmm_error *err)
{
	pmm_run_table *t = &r->table;
	const long line = t->line ? t->line : r->line, col = t->column;
	if (!t->given) {
		if (t->sd_given || t->samples > 0)
			return pmm_error_set(err, PMM_EDATA, r->source, line, col,
					     "run '%s' gives %s but no forces: add X, Y, N (or X', Y', N'), or remove "
					     "them", r->id, t->sd_given ? "standard deviations (sd_...)" : "samples");
		return PMM_OK;
	}
	if (r->file[0])
		return pmm_error_set(err, PMM_EDATA, r->source, line, col,
				     "run '%s' gives both a log (file) and steady forces (X, Y, N): a run is "
				     "either logged or given by its means; leave one of them empty", r->id);
	if (pmm_mode_is_dynamic(r->mode))
		return pmm_error_set(err, PMM_EDATA, r->source, line, col,
				     "run '%s' is mode %c (%s), a dynamic mode, but gives steady forces: a "
				     "steady-force table holds the means of steady runs (static drift, static "
				     "rudder ...); give this run's log in 'file' instead", r->id, r->mode,
				     pmm_mode_name(r->mode));
	if (r->input != PMM_INPUT_LOG)
		return pmm_error_set(err, PMM_EDATA, r->source, line, col,
				     "run '%s' gives steady forces: 'input' describes a log and does not apply", r->id);
	for (int k = 0; k < 3; k++) {
		const unsigned bit = 1u << k;
		if (!(t->given & bit))
			return pmm_error_set(err, PMM_EDATA, r->source, line, col,
					     "run '%s' gives steady forces without %s: a steady-force row needs X, Y "
					     "and N (each dimensional or primed: %s [%s] or %s')", r->id, force_name[k],
					     force_name[k], k == 2 ? "N*m" : "N", force_name[k]);
		if (!(t->sd_given & bit))
			continue;
		const int fp = (t->primed & bit) != 0, sp = (t->sd_primed & bit) != 0;
		if (fp != sp)
			return pmm_error_set(err, PMM_EDATA, r->source, line, col,
					     "run '%s' gives %s%s with sd_%s%s: the standard deviation is of the same kind "
					     "as its mean; use sd_%s%s", r->id, force_name[k], fp ? "'" : "",
					     force_name[k], sp ? "'" : "", force_name[k], fp ? "'" : "");
		/* an sd without a unit of its own is in its force's unit */
		if (!fp && !(t->sd_unit & bit)) {
			t->sd[k] *= t->unit[k];
			t->sd_unit |= bit;
		}
	}
	return PMM_OK;
}

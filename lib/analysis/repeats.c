/* Repeat runs: the same mode and condition, the same set state within
 * tolerances. One home for the rule, so that every user groups runs alike. */
#include <pmm/repeats.h>

#include <math.h>
#include <string.h>

void pmm_repeats_tol_default(pmm_repeat_tol *t)
{
	t->h_T = 0.01;
	t->speed = 0.005;
	t->angle = 0.1 * M_PI / 180;
	t->eta = 0.005;
	t->amplitude = 0.01;
	t->frequency = 0.005;
}

static int near_rel(double a, double b, double rel)
{
	double m = fmax(fabs(a), fabs(b));
	return m == 0 || fabs(a - b) <= rel * m;
}

int pmm_repeats_match(const pmm_run *a, const pmm_run *b, const pmm_repeat_tol *t)
{
	if (a->mode != b->mode || fabs(a->h_T - b->h_T) > t->h_T)
		return 0;
	/* marked in the runs list: the mark decides */
	if (a->repeat[0] || b->repeat[0])
		return !strcmp(a->repeat, b->repeat);
	if (!near_rel(a->speed, b->speed, t->speed) || fabs(a->drift - b->drift) > t->angle ||
	    fabs(a->rudder - b->rudder) > t->angle || fabs(a->eta - b->eta) > t->eta ||
	    !near_rel(a->yaw_rate, b->yaw_rate, t->frequency))  /* a rotating arm's turn (H) */
		return 0;
	if (!pmm_mode_is_dynamic(a->mode))
		return 1;
	return near_rel(a->sway_amplitude, b->sway_amplitude, t->amplitude) &&
	       near_rel(a->yaw_amplitude, b->yaw_amplitude, t->amplitude) &&
	       near_rel(a->surge_amplitude, b->surge_amplitude, t->amplitude) &&
	       near_rel(a->omega, b->omega, t->frequency);
}

size_t pmm_repeats_find(const pmm_campaign *c, const pmm_repeat_tol *t, const unsigned char *want,
			size_t *group)
{
	size_t ngroups = 0;
	for (size_t i = 0; i < c->nrun; i++) {
		group[i] = i;
		if (want && !want[i])
			continue;
		for (size_t j = 0; j < i; j++) {
			if (group[j] != j || (want && !want[j]) || !pmm_repeats_match(&c->run[j], &c->run[i], t))
				continue;
			group[i] = j;
			break;
		}
	}
	for (size_t i = 0; i < c->nrun; i++)
		if (group[i] == i)
			for (size_t j = i + 1; j < c->nrun; j++)
				if (group[j] == i) {
					ngroups++;
					break;
				}
	return ngroups;
}

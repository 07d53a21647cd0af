/* The test-mode table (pmm/mode.h) against what it must agree with: the
 * terms docs/design-matrices.md prints per mode, the row builders of
 * pmm_design_add_runs (every mode gives rows), the plot families of
 * `pmm plot fit`, and the lookups of letters that are not in it. */
#include "check.h"

#include <pmm/pmm.h>

#include <stdlib.h>
#include <string.h>

/* "0, n, v\|v\|" -> "0 n v|v|"; "(none)" -> "". */
static void doc_terms(const char *cell, char *out, size_t size)
{
	size_t n = 0;
	while (*cell == ' ')
		cell++;
	if (!strncmp(cell, "(none)", 6))
		cell += 6;
	for (; *cell && n + 1 < size; cell++) {
		if (*cell == '\\')
			continue;
		if (*cell == ',')
			continue;
		out[n++] = *cell;
	}
	while (n > 0 && out[n - 1] == ' ')
		n--;
	out[n] = '\0';
}

/* The rows of the "What each mode identifies" table: mode letter, X cell,
 * Y and N cell (cells split on '|' not escaped by '\'). */
static void check_against_doc(void)
{
	FILE *f = fopen(PMM_SOURCE_DIR "/docs/design-matrices.md", "r");
	CHECK(f != NULL, "docs/design-matrices.md opens");
	if (!f)
		return;
	char line[512];
	int in = 0, seen[PMM_MODE_COUNT] = {0};
	while (fgets(line, sizeof line, f)) {
		if (!strncmp(line, "## ", 3))
			in = strstr(line, "What each mode identifies") != NULL;
		if (!in || line[0] != '|' || line[2] < 'A' || line[2] > 'Z' || line[3] != ' ')
			continue;
		char *cell[4] = {0};
		int nc = 0;
		for (char *p = line; *p && nc < 4; p++)
			if (*p == '|' && (p == line || p[-1] != '\\')) {
				*p = '\0';
				cell[nc++] = p + 1;
			}
		CHECK(nc == 4, "three cells in the doc's row of mode %c", line[2]);
		if (nc != 4)
			continue;
		const pmm_mode_desc *d = pmm_mode_find(line[2]);
		CHECK(d != NULL, "the doc's mode %c is in the table", line[2]);
		if (!d)
			continue;
		seen[pmm_mode_index(d->letter)] = 1;
		char x[128], yn[128];
		doc_terms(cell[1], x, sizeof x);
		doc_terms(cell[2], yn, sizeof yn);
		CHECK(!strcmp(x, d->terms_x), "mode %c X: doc '%s', table '%s'", d->letter, x, d->terms_x);
		CHECK(!strcmp(yn, d->terms_yn), "mode %c Y, N: doc '%s', table '%s'", d->letter, yn, d->terms_yn);
		CHECK(!strncmp(cell[0] + 3, d->name, strlen(d->name)) ||
			      (d->letter == 'E' && strstr(cell[0], "sway and yaw")),
		      "mode %c named '%s' in the doc's row '%s'", d->letter, d->name, cell[0]);
	}
	fclose(f);
	for (int i = 0; i < PMM_MODE_COUNT; i++)
		CHECK(seen[i], "mode %c is in docs/design-matrices.md", pmm_mode_at((size_t)i)->letter);
}

/* A result of mode d: one harmonic of sway, yaw and surge motion so that
 * every term has values, forces with K = 1. */
static pmm_run_result result_of(const pmm_mode_desc *d)
{
	pmm_run_result r;
	memset(&r, 0, sizeof r);
	r.mode = d->letter;
	r.U = 0.5848;
	r.lpp = 8.125;
	r.h_T = 1.5;
	r.Fn = 0.0655;
	r.eta = 1.0;
	r.beta = -0.05;
	r.delta = 0.1;
	r.motion.speed_const = r.U;
	r.motion.yaw_const = r.beta;
	r.X.mean = r.Y.mean = r.N.mean = 0.001;
	if (d->dynamic) {
		r.omega = 0.3768;
		pmm_fourier *m[3] = {&r.motion.sway, &r.motion.yaw, &r.motion.speed};
		for (int j = 0; j < 3; j++) {
			m[j]->K = 1;
			m[j]->omega = r.omega;
			m[j]->b[1] = 0.01;
		}
		m[2]->c0 = r.U;
		r.motion.has_sway = (d->motion & PMM_MOTION_SWAY) != 0;
		r.motion.has_yaw = (d->motion & PMM_MOTION_YAW) != 0;
		r.motion.has_speed = (d->motion & PMM_MOTION_SURGE) != 0;
		r.fy.K = 1;
		r.fy.omega = r.omega;
		r.fy.a[1] = 0.02;
		r.fx = r.fn_ = r.fy;
	}
	return r;
}

/* Every mode of the table has a row builder: its runs give rows, one for a
 * steady run, 1 + 2K for a harmonic one. A mode added to the table without
 * one makes pmm_design_add_runs fail here. */
static void every_mode_gives_rows(void)
{
	pmm_term t[2];
	size_t nt = 0;
	CHECK(pmm_structure_parse_terms("0 n", t, 2, &nt, NULL) == PMM_OK && nt == 2, "terms");
	for (size_t i = 0; i < PMM_MODE_COUNT; i++) {
		const pmm_mode_desc *d = pmm_mode_at(i);
		pmm_run_result r = result_of(d);
		for (int eq = PMM_EQ_X; eq <= PMM_EQ_N; eq++) {
			pmm_design *des = pmm_design_new(eq, t, nt);
			pmm_rows_opts o;
			pmm_design_rows_default(&o);
			o.K = 1;
			pmm_error err = {0};
			size_t nruns = 0;
			int st = des ? pmm_design_add_runs(des, NULL, &r, 1, r.h_T, r.Fn, &o, &nruns, NULL, &err)
				     : PMM_ENOMEM;
			const size_t want = d->rows == PMM_MODE_ROWS_STEADY ? 1 : 3;
			CHECK(st == PMM_OK && nruns == 1 && des->n == want,
			      "mode %c equation %d: status %d (%s), %zu rows, want %zu", d->letter, eq, st, err.text,
			      des ? des->n : 0, want);
			CHECK(d->dynamic == (d->rows == PMM_MODE_ROWS_CYCLE), "mode %c: harmonic rows iff dynamic",
			      d->letter);
			pmm_design_free(des);
		}
	}
	/* a letter outside the table has no builder: an error, not steady rows */
	pmm_run_result q = result_of(pmm_mode_at(0));
	q.mode = 'Q';
	pmm_design *des = pmm_design_new(PMM_EQ_Y, t, nt);
	pmm_rows_opts o;
	pmm_design_rows_default(&o);
	pmm_error err = {0};
	CHECK(pmm_design_add_runs(des, NULL, &q, 1, q.h_T, q.Fn, &o, NULL, NULL, &err) == PMM_EINVAL &&
		      strstr(err.text, "no row builder"),
	      "mode Q refused: %s", err.text);
	pmm_design_free(des);
}

static void table_itself(void)
{
	char seen[128] = {0};
	for (size_t i = 0; i < PMM_MODE_COUNT; i++) {
		const pmm_mode_desc *d = pmm_mode_at(i);
		CHECK(d && d->letter > 0 && d->letter < 128 && !seen[d->letter], "row %zu: a letter of its own", i);
		if (!d)
			continue;
		seen[d->letter] = 1;
		CHECK(pmm_mode_index(d->letter) == (int)i && pmm_mode_find(d->letter) == d, "mode %c found", d->letter);
		CHECK(pmm_mode_name(d->letter) == d->name && d->name && *d->name, "mode %c named", d->letter);
		/* steady modes vary an angle and impose no motion; harmonic ones
		 * impose one and vary none */
		CHECK(d->dynamic ? (d->motion != 0 && d->varied == PMM_VARIED_NONE)
				 : (d->motion == 0 && d->varied != PMM_VARIED_NONE),
		      "mode %c: motion and varied agree with steady/harmonic", d->letter);
		CHECK(pmm_mode_is_dynamic(d->letter) == d->dynamic && pmm_mode_motion(d->letter) == d->motion,
		      "mode %c lookups", d->letter);
		/* its terms parse, and are those pmm_structure_text gives */
		pmm_term t[32];
		size_t n;
		CHECK(pmm_structure_parse_terms(d->terms_x, t, 32, &n, NULL) == PMM_OK &&
			      pmm_structure_parse_terms(d->terms_yn, t, 32, &n, NULL) == PMM_OK,
		      "mode %c terms parse", d->letter);
		CHECK(!strcmp(pmm_structure_text(PMM_EQ_X, d->letter), d->terms_x) &&
			      !strcmp(pmm_structure_text(PMM_EQ_N, d->letter), d->terms_yn),
		      "mode %c: structure text from the table", d->letter);
		/* its plot family exists */
		CHECK(!d->plot_kind || pmm_plot_fit_kind_parse(d->plot_kind) >= 0, "mode %c plot family '%s'",
		      d->letter, d->plot_kind ? d->plot_kind : "");
	}
	CHECK(pmm_mode_at(PMM_MODE_COUNT) == NULL, "nothing beyond the table");
	CHECK(pmm_mode_find('Q') == NULL && pmm_mode_index('a') == -1 && pmm_mode_name(0) == NULL &&
		      !pmm_mode_is_dynamic('Z') && pmm_mode_motion('Z') == 0,
	      "letters outside the table");
	CHECK(pmm_structure_text(PMM_EQ_X, 'Q') == NULL, "no terms for an unknown mode");
}

int main(void)
{
	static check_step *const steps[] = {table_itself, check_against_doc, every_mode_gives_rows};
	return check_run(CHECK_STEPS(steps));
}

/* The free-running record file: metadata and the channel map in '#' lines
 * ("# scale = full", "# h/T = 11.9", "# channel rudder = delta deg", the
 * campaign's COLUMN [UNIT] [FACTOR] convention and unit table), the samples
 * through the project's series reader, every channel converted to SI. */
#include <pmm/replay.h>
#include <pmm/series.h>
#include <pmm/units.h>

#include "cfgvalue.h"
#include "names.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const rec_keys[PMM_REC_COUNT] = {
	"time", "rudder", "propeller", "rate", "u", "v", "r", "psi", "x", "y",
};

static const pmm_dimension rec_quantity[PMM_REC_COUNT] = {
	PMM_Q_TIME, PMM_Q_ANGLE, PMM_Q_REVOLUTIONS, PMM_Q_NONE, PMM_Q_SPEED, PMM_Q_SPEED,
	PMM_Q_RATE, PMM_Q_ANGLE, PMM_Q_LENGTH, PMM_Q_LENGTH,
};

/* default column names, in the order they are tried */
static const char *const rec_defaults[PMM_REC_COUNT][3] = {
	{ "time", "t", "Time" }, { "rudder", "delta", NULL }, { "propeller", "n", "rps" },
	{ "rate", NULL, NULL },  { "u", NULL, NULL },        { "v", NULL, NULL },
	{ "r", NULL, NULL },     { "psi", "heading", NULL }, { "x", "x0", NULL },
	{ "y", "y0", NULL },
};

const char *pmm_replay_record_channel_key(int ch)
{
	return pmm_name_at(rec_keys, PMM_REC_COUNT, ch);
}

typedef struct map {
	char column[PMM_REC_COUNT][128];
	double factor[PMM_REC_COUNT];
	int mapped[PMM_REC_COUNT];
} map;

static char *trim(char *s)
{
	while (*s == ' ' || *s == '\t')
		s++;
	size_t n = strlen(s);
	while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\n' || s[n - 1] == '\r'))
		s[--n] = '\0';
	return s;
}

static int channel_line(const char *path, long line, char *spec, map *mp, pmm_error *err)
{
	char *eq = strchr(spec, '=');
	if (!eq)
		return pmm_error_set(err, PMM_EPARSE, path, line, 0,
				     "channel line: expected '# channel KEY = COLUMN [UNIT] [FACTOR]'");
	*eq = '\0';
	char *key = trim(spec), *value = trim(eq + 1);
	int id = -1;
	for (int k = 0; k < PMM_REC_COUNT; k++)
		if (!strcmp(key, rec_keys[k]))
			id = k;
	if (id < 0)
		return pmm_error_set(err, PMM_EPARSE, path, line, 0,
				     "channel '%s': expected time, rudder, propeller, rate, u, v, r, psi, x or y", key);
	char buf[512], *tok[4], msg[256];
	int n = pmm_cfg_tokens(value, tok, 3, buf, sizeof buf);
	if (n < 1)
		return pmm_error_set(err, PMM_EPARSE, path, line, 0,
				     "channel %s: expected COLUMN [UNIT] [FACTOR], e.g. 'delta deg' or 'r deg/s -1'", key);
	const char *unit = n >= 2 ? tok[1] : pmm_units_si(rec_quantity[id]);
	double uf, f = 1.0;
	if (pmm_units_factor(rec_quantity[id], unit, &uf) != PMM_OK) {
		char list[160];
		return pmm_error_set(err, PMM_EPARSE, path, line, 0, "channel %s: unknown %s unit '%s' (expected one of: %s)",
				     key, pmm_units_dimension_name(rec_quantity[id]), unit,
				     pmm_units_list(rec_quantity[id], list, sizeof list));
	}
	if (n == 3 && (pmm_cfg_number(tok[2], &f, msg, sizeof msg) || f == 0.0))
		return pmm_error_set(err, PMM_EPARSE, path, line, 0,
				     "channel %s: the third item is a non-zero factor (e.g. -1 to flip the sign)", key);
	snprintf(mp->column[id], sizeof mp->column[id], "%s", tok[0]);
	mp->factor[id] = uf * f;
	mp->mapped[id] = 1;
	return PMM_OK;
}

/* The metadata in the comment lines before the header. */
static int read_meta(const char *path, map *mp, pmm_record *rec, pmm_error *err)
{
	FILE *fp = fopen(path, "r");
	if (!fp)
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot open the record");
	char *buf = NULL;
	size_t cap = 0;
	long line = 0;
	int st = PMM_OK;
	while (!st && getline(&buf, &cap, fp) > 0) {
		line++;
		char *s = trim(buf);
		if (*s != '#') {
			if (*s)
				break; /* the header: the metadata is over */
			continue;
		}
		s = trim(s + 1);
		char msg[256];
		if (!strncmp(s, "channel ", 8)) {
			st = channel_line(path, line, s + 8, mp, err);
		} else if (!strncmp(s, "scale", 5) && strchr(s, '=')) {
			char *v = trim(strchr(s, '=') + 1);
			if (!strcmp(v, "full"))
				rec->full_scale = 1;
			else if (!strcmp(v, "model"))
				rec->full_scale = 0;
			else
				st = pmm_error_set(err, PMM_EPARSE, path, line, 0, "scale '%s': expected full or model", v);
		} else if (!strncmp(s, "h/T", 3) && strchr(s, '=')) {
			if (pmm_cfg_number(trim(strchr(s, '=') + 1), &rec->h_T, msg, sizeof msg) || !(rec->h_T > 0))
				st = pmm_error_set(err, PMM_EPARSE, path, line, 0, "h/T: expected a number > 0");
		}
	}
	free(buf);
	fclose(fp);
	return st;
}

/* The column of channel id: the mapped one, or the first default name the
 * header has; NULL when absent. */
static const char *resolve(const map *mp, int id, char **names, size_t nf)
{
	if (mp->mapped[id])
		return mp->column[id];
	for (int k = 0; k < 3 && rec_defaults[id][k]; k++)
		for (size_t i = 0; i < nf; i++)
			if (!strcmp(names[i], rec_defaults[id][k]))
				return rec_defaults[id][k];
	return NULL;
}

/* A sample at the same time as the one before (a logger's repeated
 * stamp, an event written twice) is dropped: the first is kept. */
static void drop_repeats(pmm_record *rec)
{
	size_t k = 0;
	for (size_t i = 0; i < rec->n; i++) {
		if (k > 0 && rec->ch[PMM_REC_TIME][i] == rec->ch[PMM_REC_TIME][k - 1])
			continue;
		for (int c = 0; c < PMM_REC_COUNT; c++)
			if (rec->ch[c])
				rec->ch[c][k] = rec->ch[c][i];
		k++;
	}
	rec->n = k;
}

static int check(pmm_record *rec, pmm_error *err)
{
	drop_repeats(rec);
	if (rec->n < 2)
		return pmm_error_set(err, PMM_EDATA, rec->path, 0, 0, "a record needs at least 2 samples");
	for (size_t i = 1; i < rec->n; i++)
		if (!(rec->ch[PMM_REC_TIME][i] > rec->ch[PMM_REC_TIME][i - 1]))
			return pmm_error_set(err, PMM_EDATA, rec->path, 0, 0,
					     "time must increase: sample %zu (t = %g s) after t = %g s", i + 1,
					     rec->ch[PMM_REC_TIME][i], rec->ch[PMM_REC_TIME][i - 1]);
	if (!rec->ch[PMM_REC_U])
		return pmm_error_set(err, PMM_EDATA, rec->path, 0, 0,
				     "no u channel: the replay starts from the recorded surge speed "
				     "(map it with '# channel u = COLUMN UNIT')");
	if (!rec->ch[PMM_REC_PROPELLER] == !rec->ch[PMM_REC_RATE])
		return pmm_error_set(err, PMM_EDATA, rec->path, 0, 0,
				     "give the propeller rate as exactly one of 'propeller' (rps) and 'rate' (n/n0)");
	if (!(rec->ch[PMM_REC_U][0] > 0.0))
		return pmm_error_set(err, PMM_EDATA, rec->path, 0, 0, "the first u must be > 0 (ahead)");
	if (rec->ch[PMM_REC_PROPELLER] && !(rec->ch[PMM_REC_PROPELLER][0] > 0.0))
		return pmm_error_set(err, PMM_EDATA, rec->path, 0, 0,
				     "the first propeller rate must be > 0: it is the approach's");
	if (!rec->ch[PMM_REC_X] != !rec->ch[PMM_REC_Y])
		return pmm_error_set(err, PMM_EDATA, rec->path, 0, 0, "a position needs both x and y");
	return PMM_OK;
}

int pmm_replay_record_read(const char *path, pmm_record **out, pmm_error *err)
{
	pmm_error_clear(err);
	if (!path || !out)
		return PMM_EINVAL;
	*out = NULL;
	pmm_record *rec = calloc(1, sizeof *rec);
	if (!rec)
		return PMM_ENOMEM;
	rec->full_scale = 1;
	rec->h_T = NAN;
	snprintf(rec->path, sizeof rec->path, "%s", path);
	map mp;
	memset(&mp, 0, sizeof mp);
	for (int k = 0; k < PMM_REC_COUNT; k++)
		mp.factor[k] = 1.0;
	char **names = NULL;
	size_t nf = 0;
	int st = read_meta(path, &mp, rec, err);
	if (!st)
		st = pmm_series_header(path, &names, &nf, err);
	const char *want[PMM_REC_COUNT];
	int idx[PMM_REC_COUNT];
	size_t nwant = 0;
	for (int k = 0; !st && k < PMM_REC_COUNT; k++) {
		const char *c = resolve(&mp, k, names, nf);
		idx[k] = -1;
		if (!c && (k == PMM_REC_TIME || k == PMM_REC_RUDDER))
			st = pmm_error_set(err, PMM_ENOTFOUND, path, 0, 0,
					   "no %s column: map it with '# channel %s = COLUMN UNIT'", rec_keys[k], rec_keys[k]);
		if (c) {
			idx[k] = (int)nwant;
			want[nwant++] = c;
		}
	}
	pmm_series *s = NULL;
	if (!st)
		st = pmm_series_read(path, want, nwant, &s, err);
	if (!st) {
		rec->n = s->nrow;
		for (int k = 0; !st && k < PMM_REC_COUNT; k++) {
			if (idx[k] < 0)
				continue;
			rec->ch[k] = malloc((s->nrow ? s->nrow : 1) * sizeof(double));
			if (!rec->ch[k]) {
				st = PMM_ENOMEM;
				break;
			}
			for (size_t i = 0; i < s->nrow; i++)
				rec->ch[k][i] = s->col[idx[k]][i] * mp.factor[k];
		}
		if (!st)
			st = check(rec, err);
	}
	pmm_series_free(s);
	pmm_series_names_free(names, nf);
	if (st) {
		pmm_replay_record_free(rec);
		return st;
	}
	*out = rec;
	return PMM_OK;
}

void pmm_replay_record_free(pmm_record *r)
{
	if (!r)
		return;
	for (int k = 0; k < PMM_REC_COUNT; k++)
		free(r->ch[k]);
	free(r);
}

/* The shared INI reading (inifile.h). libinih does not tell its handler the
 * line, does not see NUL bytes (fgets stops at none) and lets a later key or
 * section silently override an earlier one, so the file is fed to
 * ini_parse_stream through a reader that reads bounded lines, counts them,
 * classifies each one as libinih will (comment, section, key, continuation)
 * and records sections; the handler trampoline records the keys of the
 * current section. Keys are only compared within a section because a
 * section may be given once. */
#include "grow.h"
#include "inifile.h"
#include "textio.h"

#include <ini.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct seen {
	char *name;
	long line;
};

struct seen_list {
	struct seen *v;
	size_t n, cap;
};

struct pmm_ini_state {
	FILE *fp;
	pmm_text_limits lim;
	char *buf;
	size_t cap, total;
	int multiline;
	int have_prev;               /* a key was read in this section (libinih's prev_name) */
	char prev[128];              /* that key, for messages */
	long prev_line;
	int continuation;            /* the line just read continues prev */
	struct seen_list sections;
	struct seen_list keys;       /* of the current section */
	pmm_ini_handler fn;
	void *user;
	pmm_error *err;
	int status;
};

static void seen_clear(struct seen_list *l)
{
	for (size_t i = 0; i < l->n; i++)
		free(l->v[i].name);
	l->n = 0;
}

static void seen_free(struct seen_list *l)
{
	seen_clear(l);
	free(l->v);
}

/* Adds name at line; returns the earlier entry of the same name, if any. */
static const struct seen *seen_add(struct pmm_ini_state *s, struct seen_list *l, const char *name,
				   size_t len, long line)
{
	for (size_t i = 0; i < l->n; i++)
		if (strlen(l->v[i].name) == len && !memcmp(l->v[i].name, name, len))
			return &l->v[i];
	struct seen *v = pmm_grow(l->v, l->n, &l->cap, sizeof *v, 16);
	if (!v) {
		s->status = pmm_error_set(s->err, PMM_ENOMEM, NULL, line, 0, "out of memory");
		return NULL;
	}
	l->v = v;
	char *d = malloc(len + 1);
	if (!d) {
		s->status = pmm_error_set(s->err, PMM_ENOMEM, NULL, line, 0, "out of memory");
		return NULL;
	}
	memcpy(d, name, len);
	d[len] = '\0';
	l->v[l->n].name = d;
	l->v[l->n++].line = line;
	return NULL;
}

/* A [section] line: libinih takes the text up to the first ']'. */
static void section_line(pmm_ini *ini, struct pmm_ini_state *s, const char *start)
{
	const char *end = strchr(start + 1, ']');
	if (!end)
		return;  /* libinih reports the syntax error */
	ini->section_line = ini->line;
	ini->new_section = 1;
	s->have_prev = 0;
	seen_clear(&s->keys);
	size_t len = (size_t)(end - start - 1);
	const struct seen *old = seen_add(s, &s->sections, start + 1, len, ini->line);
	if (old)
		s->status = pmm_error_set(s->err, PMM_EPARSE, ini->path, ini->line, 1,
					  "section [%s] is given twice, at lines %ld and %ld: merge them into one",
					  old->name, old->line, ini->line);
}

static char *reader(char *str, int num, void *stream)
{
	pmm_ini *ini = stream;
	struct pmm_ini_state *s = ini->state_;
	if (s->status != PMM_OK)
		return NULL;
	ssize_t n = pmm_text_getline(&s->buf, &s->cap, s->fp, &s->lim, ini->path, ini->line + 1,
				     &s->total, s->err);
	if (n <= 0) {
		s->status = (int)n;
		return NULL;
	}
	ini->line++;
	/* libinih's buffer holds num - 1 bytes with the '\n' */
	size_t body = (size_t)n - (s->buf[n - 1] == '\n');
	if (body + 2 > (size_t)num) {
		s->status = pmm_error_set(s->err, PMM_EPARSE, ini->path, ini->line, num - 2,
					  "line longer than %d characters (the INI reader's line buffer)",
					  num - 3);
		return NULL;
	}
	memcpy(str, s->buf, (size_t)n + 1);
	ini->text = str;
	ini->text_size = (size_t)num;
	/* classify the line as libinih will (after a UTF-8 BOM on line 1) */
	const char *line = str;
	if (ini->line == 1 && !memcmp(line, "\xEF\xBB\xBF", 3))
		line += 3;
	const char *start = line + strspn(line, " \t\r\n\f\v");
	s->continuation = 0;
	if (*start == '\0' || *start == ';' || *start == '#')
		return str;
	if (s->have_prev && start > line) {
		s->continuation = 1;
		if (!s->multiline) {
			s->status = pmm_error_set(s->err, PMM_EPARSE, ini->path, ini->line, 1,
						  "an indented line continues the value of '%s' (line %ld), and "
						  "values here are one line each: remove the indentation",
						  s->prev, s->prev_line);
			return NULL;
		}
		return str;
	}
	if (*start == '[')
		section_line(ini, s, start);
	return s->status == PMM_OK ? str : NULL;
}

static int trampoline(void *user, const char *section, const char *name, const char *value)
{
	pmm_ini *ini = user;
	struct pmm_ini_state *s = ini->state_;
	if (s->status != PMM_OK)
		return 0;
	ini->continued = s->continuation;
	if (!s->continuation) {
		const struct seen *old = seen_add(s, &s->keys, name, strlen(name), ini->line);
		if (s->status != PMM_OK)
			return 0;
		if (old) {
			s->status = pmm_error_set(s->err, PMM_EPARSE, ini->path, ini->line, 1,
						  "[%s] %s is given twice, at lines %ld and %ld: keep one", section,
						  name, old->line, ini->line);
			return 0;
		}
		s->have_prev = 1;
		snprintf(s->prev, sizeof s->prev, "%s", name);
		s->prev_line = ini->line;
	}
	s->status = s->fn(ini, s->user, section, name, value);
	ini->new_section = 0;
	return s->status == PMM_OK;
}

int pmm_ini_read(const char *path, const char *hint, int multiline, pmm_ini_handler fn, void *user,
		 pmm_error *err)
{
	struct pmm_ini_state s = {.multiline = multiline, .fn = fn, .user = user, .err = err,
				  .status = PMM_OK};
	pmm_ini ini = {.path = path, .state_ = &s};
	int st = pmm_text_limits_get(&s.lim, err);
	if (st == PMM_OK)
		st = pmm_text_open(path, &s.lim, hint, &s.fp, err);
	if (st != PMM_OK)
		return st;
	int rc = ini_parse_stream(reader, &ini, trampoline, &ini);
	st = s.status;
	if (st == PMM_OK && rc != 0)
		st = pmm_error_set(err, rc == -2 ? PMM_ENOMEM : PMM_EPARSE, path, rc > 0 ? rc : 0, 1,
				   rc == -2 ? "out of memory"
					    : "expected '[section]', 'key = value' or a comment");
	fclose(s.fp);
	free(s.buf);
	seen_free(&s.sections);
	seen_free(&s.keys);
	return st;
}

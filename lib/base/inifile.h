/* Private: the INI reading that every INI reader shares (the campaign file,
 * the synth plan and any later one): libinih fed through a bounded line
 * reader (textio.h), with the line of every key, and the rules that hold for
 * every INI file pmm reads:
 *  - a section given twice, or a key given twice in one section, is an
 *    error naming both lines (a second [ship] silently overriding the first
 *    is how a wrong Lpp reaches a model);
 *  - a NUL byte, a line longer than libinih's buffer, or a file larger than
 *    PMM_HEADER_MAX is an error;
 *  - an indented line continuing the previous key's value (libinih's
 *    multi-line values) is passed on only when the reader allows it;
 *  - a line that is neither a section, a key = value nor a comment is an
 *    error at its line. */
#ifndef PMM_INIFILE_H
#define PMM_INIFILE_H

#include <pmm/error.h>
#include <stddef.h>

#pragma GCC visibility push(hidden)

struct pmm_ini_state;

/* What a handler may know of the key it is given. */
typedef struct pmm_ini {
	const char *path;
	long line;          /* the key's line */
	long section_line;  /* the line of the current [section] header, 0 before any */
	int new_section;    /* 1 on the first key after a [section] header */
	int continued;      /* 1 when value is an indented continuation line */
	const char *text;   /* the buffer of the key's line, as libinih parses it (NULs
			     * inserted): value points into it */
	size_t text_size;
	struct pmm_ini_state *state_;
} pmm_ini;

/* Called for every key (and continuation line). Returns PMM_OK to go on, or
 * an error status after filling err, which stops the reading. */
typedef int (*pmm_ini_handler)(pmm_ini *ini, void *user, const char *section, const char *name,
			       const char *value);

/* Reads path (opened with pmm_text_open; hint is added to the message when
 * it is a folder). multiline: 1 to pass continuation lines on, 0 to refuse
 * them. Returns PMM_OK or the first error: the handler's, or PMM_EIO /
 * PMM_EPARSE / PMM_ENOMEM with err filled. */
int pmm_ini_read(const char *path, const char *hint, int multiline, pmm_ini_handler fn, void *user,
		 pmm_error *err);

#pragma GCC visibility pop

#endif

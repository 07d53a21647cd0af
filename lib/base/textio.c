/* Bounded, checked opening and reading of text files from outside (see
 * textio.h). A FIFO is opened without blocking and polled for its writer, so
 * that a FIFO nobody writes to ends after PMM_FIFO_WAIT seconds instead of
 * hanging; once data flows it is read like a file that is still growing. */
#include "textio.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static int env_size(const char *name, size_t def, size_t *out, pmm_error *err)
{
	const char *s = getenv(name);
	*out = def;
	if (!s || !*s)
		return PMM_OK;
	char *end;
	errno = 0;
	unsigned long long v = strtoull(s, &end, 10);
	if (*end || errno || v < 1 || s[0] == '-' || v > (unsigned long long)(SIZE_MAX / 2))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "environment variable %s: expected a whole number of bytes >= 1, found '%s'",
				     name, s);
	*out = (size_t)v;
	return PMM_OK;
}

int pmm_text_limits_get(pmm_text_limits *lim, pmm_error *err)
{
	int st = env_size("PMM_LINE_MAX", PMM_LINE_MAX_DEFAULT, &lim->line_max, err);
	if (st == PMM_OK)
		st = env_size("PMM_HEADER_MAX", PMM_HEADER_MAX_DEFAULT, &lim->header_max, err);
	lim->fifo_wait = PMM_FIFO_WAIT_DEFAULT;
	const char *s = getenv("PMM_FIFO_WAIT");
	if (st == PMM_OK && s && *s) {
		char *end;
		double v = strtod(s, &end);
		if (*end || !(v > 0) || !isfinite(v))
			return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
					     "environment variable PMM_FIFO_WAIT: expected seconds > 0, found '%s'",
					     s);
		lim->fifo_wait = v;
	}
	return st;
}

int pmm_text_path_check(const char *path, const char *what, pmm_error *err)
{
	if (!path || !*path)
		return pmm_error_set(err, PMM_EPARSE, NULL, 0, 0, "%s: the path is empty", what);
	for (const unsigned char *c = (const unsigned char *)path; *c; c++)
		if (*c < 0x20 || *c == 0x7f)
			return pmm_error_set(err, PMM_EPARSE, NULL, 0, 0,
					     "%s: the path holds a control character (byte 0x%02x at position %ld); "
					     "rename the file",
					     what, *c, (long)((const char *)c - path) + 1);
	return PMM_OK;
}

static const char *kind_of(mode_t m)
{
	if (S_ISDIR(m))
		return "a folder";
	if (S_ISCHR(m) || S_ISBLK(m))
		return "a device";
	if (S_ISSOCK(m))
		return "a socket";
	return "not a regular file";
}

/* Waits for a FIFO's writer: PMM_OK once data or an end of file is there. */
static int fifo_wait(int fd, const char *path, double seconds, pmm_error *err)
{
	struct pollfd pf = {.fd = fd, .events = POLLIN};
	int ms = seconds * 1000 > 2e9 ? 2000000000 : (int)ceil(seconds * 1000);
	int n;
	do
		n = poll(&pf, 1, ms);
	while (n < 0 && errno == EINTR);
	if (n == 0)
		return pmm_error_set(err, PMM_EIO, path, 0, 0,
				     "a FIFO with no writer for %g s (PMM_FIFO_WAIT)", seconds);
	if (n < 0)
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot read: %s", strerror(errno));
	int fl = fcntl(fd, F_GETFL);
	if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) < 0)
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot read: %s", strerror(errno));
	return PMM_OK;
}

int pmm_text_open(const char *path, const pmm_text_limits *lim, const char *hint, FILE **fp,
		  pmm_error *err)
{
	*fp = NULL;
	int st = pmm_text_path_check(path, "file name", err);
	if (st != PMM_OK)
		return st;
	pmm_text_limits own;
	if (!lim) {
		if ((st = pmm_text_limits_get(&own, err)) != PMM_OK)
			return st;
		lim = &own;
	}
	/* O_NONBLOCK: opening a FIFO must not wait for a writer; a regular file
	 * ignores it, and it is cleared for FIFOs below */
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
	if (fd < 0) {
		if (errno == ENOMEM)
			return pmm_error_set(err, PMM_ENOMEM, path, 0, 0, "out of memory");
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
	}
	struct stat sb;
	if (fstat(fd, &sb) != 0) {
		st = pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot read: %s", strerror(errno));
	} else if (S_ISFIFO(sb.st_mode)) {
		st = fifo_wait(fd, path, lim->fifo_wait, err);
	} else if (!S_ISREG(sb.st_mode)) {
		st = pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot read: is %s, not a file%s%s",
				   kind_of(sb.st_mode), hint && S_ISDIR(sb.st_mode) ? "; " : "",
				   hint && S_ISDIR(sb.st_mode) ? hint : "");
	} else {
		int fl = fcntl(fd, F_GETFL);
		if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) < 0)
			st = pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot read: %s", strerror(errno));
	}
	if (st == PMM_OK && !(*fp = fdopen(fd, "rb")))
		st = errno == ENOMEM ? pmm_error_set(err, PMM_ENOMEM, path, 0, 0, "out of memory")
				     : pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
	if (st != PMM_OK)
		close(fd);
	return st;
}

static int over(const char *path, long line, size_t limit, const char *what, const char *var,
		pmm_error *err)
{
	return pmm_error_set(err, PMM_EPARSE, path, line, 0,
			     "%s %zu bytes (the limit %s): not the expected file, or set %s higher", what,
			     limit, var, var);
}

int pmm_text_line_check(const pmm_text_limits *lim, const char *path, long line, size_t len,
			pmm_error *err)
{
	return len <= lim->line_max ? PMM_OK
		: over(path, line, lim->line_max, "line longer than", "PMM_LINE_MAX", err);
}

int pmm_text_header_check(const pmm_text_limits *lim, const char *path, long line, size_t bytes,
			  pmm_error *err)
{
	return bytes <= lim->header_max ? PMM_OK
		: over(path, line, lim->header_max, "more header or settings than", "PMM_HEADER_MAX", err);
}

ssize_t pmm_text_getline(char **buf, size_t *cap, FILE *fp, const pmm_text_limits *lim,
			 const char *path, long line, size_t *total, pmm_error *err)
{
	size_t n = 0;
	int c;
	for (;;) {
		c = getc(fp);
		if (c == EOF)
			break;
		if (c == '\0')
			return pmm_error_set(err, PMM_EPARSE, path, line, 0,
					     "a NUL byte at byte %zu of the line (binary data, not text)", n + 1);
		if (n + 2 > *cap) {
			int st = pmm_text_line_check(lim, path, line, n, err);
			if (st != PMM_OK)
				return st;
			size_t nc = *cap ? 2 * *cap : 256;
			char *b = realloc(*buf, nc);
			if (!b)
				return pmm_error_set(err, PMM_ENOMEM, path, line, 0, "out of memory");
			*buf = b;
			*cap = nc;
		}
		(*buf)[n++] = (char)c;
		if (c == '\n')
			break;
	}
	if (c == EOF && ferror(fp))
		return pmm_error_set(err, PMM_EIO, path, line, 0, "read error: %s", strerror(errno));
	if (n == 0)
		return 0;
	(*buf)[n] = '\0';
	int st = pmm_text_line_check(lim, path, line, n - (c == '\n'), err);
	if (st == PMM_OK && total) {
		*total += n;
		st = pmm_text_header_check(lim, path, line, *total, err);
	}
	return st != PMM_OK ? st : (ssize_t)n;
}

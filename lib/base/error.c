/* Status codes, their texts and the error record. The record is how a parse
 * error reaches the user as "file:line:column: what was expected". */
#include <pmm/error.h>
#include <pmm/version.h>

#include <gsl/gsl_errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *pmm_version(void)
{
	return PMM_VERSION_STRING;
}

const char *pmm_error_string(int code)
{
	switch (code) {
	case PMM_OK: return "success";
	case PMM_EINVAL: return "invalid argument";
	case PMM_ENOMEM: return "out of memory";
	case PMM_EIO: return "input/output error";
	case PMM_EPARSE: return "malformed input";
	case PMM_EDATA: return "unusable data";
	case PMM_ERANGE: return "value out of range";
	case PMM_ESINGULAR: return "singular or rank-deficient problem";
	case PMM_EDIVERGE: return "computation diverged";
	case PMM_ENOTFOUND: return "not found";
	case PMM_EFAILED: return "numerical method failed";
	default: return "unknown error";
	}
}

void pmm_error_clear(pmm_error *err)
{
	if (!err)
		return;
	err->code = PMM_OK;
	err->file[0] = '\0';
	err->line = 0;
	err->column = 0;
	err->text[0] = '\0';
}

int pmm_error_set(pmm_error *err, int code, const char *file, long line,
		  long column, const char *fmt, ...)
{
	if (!err)
		return code;
	err->code = code;
	snprintf(err->file, sizeof err->file, "%s", file ? file : "");
	err->line = line;
	err->column = column;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(err->text, sizeof err->text, fmt, ap);
	va_end(ap);
	return code;
}

char *pmm_error_format(const pmm_error *err, char *buf, size_t size)
{
	if (!buf || size == 0)
		return buf;
	buf[0] = '\0';
	if (!err)
		return buf;
	size_t n = 0;
	if (err->file[0]) {
		int k = snprintf(buf, size, "%s:", err->file);
		n = k > 0 ? (size_t)k : 0;
		if (n < size && err->line > 0) {
			k = snprintf(buf + n, size - n, "%ld:", err->line);
			n += k > 0 ? (size_t)k : 0;
		}
		if (n < size && err->line > 0 && err->column > 0) {
			k = snprintf(buf + n, size - n, "%ld:", err->column);
			n += k > 0 ? (size_t)k : 0;
		}
		if (n < size) {
			k = snprintf(buf + n, size - n, " ");
			n += k > 0 ? (size_t)k : 0;
		}
	}
	if (n < size)
		snprintf(buf + n, size - n, "%s",
			 err->text[0] ? err->text : pmm_error_string(err->code));
	return buf;
}

static void gsl_handler_off(void)
{
	gsl_set_error_handler_off();
}

/* GSL's handler is one global: set once, so that threads calling this at
 * once (the analysis of several runs, the Monte Carlo draws) do not race. */
void pmm_error_gsl_quiet(void)
{
	static pthread_once_t once = PTHREAD_ONCE_INIT;
	pthread_once(&once, gsl_handler_off);
}

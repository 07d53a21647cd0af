/* The scratch folder and input files of the fuzz harnesses (fuzz_common.h). */
#include "fuzz_common.h"

#include <dirent.h>
#include <string.h>
#include <unistd.h>

static char scratch[256];
static char paths[4][512];

static void remove_scratch(void)
{
	DIR *d = opendir(scratch);
	if (d) {
		struct dirent *e;
		char p[600];
		while ((e = readdir(d)) != NULL) {
			if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
				continue;
			snprintf(p, sizeof p, "%s/%s", scratch, e->d_name);
			unlink(p);
		}
		closedir(d);
	}
	rmdir(scratch);
}

const char *fuzz_dir(void)
{
	if (scratch[0])
		return scratch;
	const char *base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
	snprintf(scratch, sizeof scratch, "%s/pmm-fuzz-XXXXXX", base);
	if (!mkdtemp(scratch)) {
		perror("pmm fuzz: mkdtemp");
		abort();
	}
	atexit(remove_scratch);
	return scratch;
}

const char *fuzz_file(int slot, const char *name, const uint8_t *data, size_t size)
{
	char *p = paths[slot & 3];
	snprintf(p, sizeof paths[0], "%s/%s", fuzz_dir(), name);
	FILE *f = fopen(p, "wb");
	if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f) != 0) {
		perror("pmm fuzz: writing the input");
		abort();
	}
	return p;
}

void fuzz_check_error(int status, const pmm_error *err)
{
	FUZZ_ASSERT(status < 0 && status >= PMM_EFAILED, "status %d", status);
	FUZZ_ASSERT(memchr(err->text, '\0', sizeof err->text) != NULL, "text not terminated");
	FUZZ_ASSERT(err->text[0] != '\0', "empty error text for status %d", status);
	FUZZ_ASSERT(err->line >= 0 && err->column >= 0, "line %ld column %ld", err->line,
		    err->column);
}

int fuzz_read_ok(int status, const pmm_error *err, const void *out)
{
	if (status == PMM_OK)
		return 1;
	fuzz_check_error(status, err);
	FUZZ_ASSERT(out == NULL, "output set on failure");
	return 0;
}

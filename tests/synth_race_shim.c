/* A preloaded shim for tests/e2e_synth_race.sh: it makes one race of two
 * synths into one folder happen every time instead of once in many runs.
 *
 * The second opendir() of the folder PMM_RACE_DIR (pmm synth's first is the
 * check of the target, the second the listing of the user's files to carry
 * over) holds until that folder, as opened, has been deleted (another synth
 * swapped its campaign in and removed the old one), at most 60 s. Then the
 * listing is read from a deleted folder: empty. PMM_RACE_MARK names a file
 * the shim writes its progress to: "called" when it is in use at all (a
 * sanitizer's own opendir can shadow it), "holding" when the hold begins
 * (the test starts the other synth then), "deleted" when the hold ended by
 * the deletion. */
#define _GNU_SOURCE
#include <dirent.h>
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static void mark(const char *what)
{
	const char *path = getenv("PMM_RACE_MARK");
	FILE *f = path ? fopen(path, "a") : NULL;
	if (f) {
		fprintf(f, "%s\n", what);
		fclose(f);
	}
}

DIR *opendir(const char *name)
{
	static DIR *(*real)(const char *);
	static int seen;
	if (!real)
		real = (DIR * (*)(const char *)) dlsym(RTLD_NEXT, "opendir");
	DIR *d = real ? real(name) : NULL;
	const char *dir = getenv("PMM_RACE_DIR");
	if (!d || !dir || strcmp(name, dir))
		return d;
	if (++seen == 1)
		mark("called");
	if (seen != 2)
		return d;
	mark("holding");
	struct stat sb;
	const struct timespec tick = {0, 5000000L};
	for (int i = 0; i < 12000; i++) {
		if (fstat(dirfd(d), &sb) == 0 && sb.st_nlink == 0) {
			mark("deleted");
			break;
		}
		nanosleep(&tick, NULL);
	}
	return d;
}

/* A preloaded shim for tests/e2e_synth_race.sh: it makes the races of two
 * synths into one folder happen every time instead of once in many runs.
 * Synth B, the one preloaded, holds at one point until the folder it is
 * reading, as opened, has been deleted (the other synth swapped its campaign
 * in and removed the old one), at most 60 s. PMM_RACE_HOLD says where:
 *   list  the second opendir() of the folder PMM_RACE_DIR (synth's first is
 *         the check of the target, the second the listing of the user's
 *         files to carry over): the listing is then read from a deleted
 *         folder, empty;
 *   link  the first linkat() of a file named README.md: the file it links
 *         is then gone (ENOENT);
 *   nolink  no hold: every linkat() of README.md fails with EPERM, as on a
 *         file system without hard links, so the file is carried by a copy.
 * PMM_RACE_MARK names a file the shim writes its progress to: "called" when
 * it is in use at all (a sanitizer's own interceptor can shadow it),
 * "holding" when the hold begins (the test starts the other synth then),
 * "deleted" when the hold ended by the deletion. */
#define _GNU_SOURCE
#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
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

/* Waits until the folder open as fd is deleted; says so. */
static void hold_until_deleted(int fd)
{
	mark("holding");
	struct stat sb;
	const struct timespec tick = {0, 5000000L};
	for (int i = 0; i < 12000; i++) {
		if (fstat(fd, &sb) == 0 && sb.st_nlink == 0) {
			mark("deleted");
			return;
		}
		nanosleep(&tick, NULL);
	}
}

static int holds_at(const char *where)
{
	const char *h = getenv("PMM_RACE_HOLD");
	return h && !strcmp(h, where);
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
	if (seen == 2 && holds_at("list"))
		hold_until_deleted(dirfd(d));
	return d;
}

int linkat(int olddirfd, const char *oldpath, int newdirfd, const char *newpath, int flags)
{
	static int (*real)(int, const char *, int, const char *, int);
	static int held;
	if (!real)
		real = (int (*)(int, const char *, int, const char *, int))dlsym(RTLD_NEXT, "linkat");
	if (!real)
		return -1;
	if (holds_at("nolink") && !strcmp(oldpath, "README.md")) {
		errno = EPERM;
		return -1;
	}
	if (holds_at("link") && !held && !strcmp(oldpath, "README.md")) {
		held = 1;
		hold_until_deleted(olddirfd);
	}
	return real(olddirfd, oldpath, newdirfd, newpath, flags);
}

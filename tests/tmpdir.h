/* A scratch folder for a test: made under $TMPDIR (or /tmp) with a name that
 * says which test made it, and removed with everything in it when the test
 * ends, unless PMM_KEEP_TMP is set (then the test says where it is); paths
 * and text files in it. Static inline functions, like check.h, so each test
 * includes what it uses. */
#ifndef PMM_TEST_TMPDIR_H
#define PMM_TEST_TMPDIR_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"

/* Makes $TMPDIR/pmm-NAME-XXXXXX (/tmp when TMPDIR is unset or too long for
 * size) into dir. Returns 0, or -1 after saying why. */
static inline int test_tmpdir_make(char *dir, size_t size, const char *name)
{
	const char *tmp = getenv("TMPDIR");
	if (!tmp || !*tmp || strlen(tmp) + strlen(name) + 13 > size)
		tmp = "/tmp";
	if ((size_t)snprintf(dir, size, "%s/pmm-%s-XXXXXX", tmp, name) >= size) {
		fprintf(stderr, "scratch folder name too long for %s\n", name);
		return -1;
	}
	if (!mkdtemp(dir)) {
		perror("mkdtemp");
		return -1;
	}
	return 0;
}

/* Removes path and everything under it (files, fifos, folders). */
static inline void test_tmpdir_remove(const char *path)
{
	DIR *d = opendir(path);
	if (!d) {
		unlink(path);
		return;
	}
	struct dirent *e;
	while ((e = readdir(d))) {
		if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
			continue;
		char sub[1024];
		if ((size_t)snprintf(sub, sizeof sub, "%s/%s", path, e->d_name) < sizeof sub)
			test_tmpdir_remove(sub);
	}
	closedir(d);
	rmdir(path);
}

/* The end of a test: removes dir, or keeps it when PMM_KEEP_TMP is set. */
static inline void test_tmpdir_done(const char *dir)
{
	if (getenv("PMM_KEEP_TMP")) {
		printf("kept %s\n", dir);
		return;
	}
	test_tmpdir_remove(dir);
}

/* dir/name in one of four rotating buffers (so that a call may take two). */
static inline const char *test_path(const char *dir, const char *name)
{
	static char buf[4][512];
	static int k;
	k = (k + 1) % 4;
	snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
	return buf[k];
}

/* Writes text to path; 0, or -1 when it cannot be written. */
static inline int test_write_text(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");
	if (!f)
		return -1;
	fputs(text, f);
	return fclose(f) == 0 ? 0 : -1;
}

/* 1 when the files a and b can both be read and hold the same bytes. */
static inline int test_same_file(const char *a, const char *b)
{
	FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
	int same = fa && fb;
	while (same) {
		int ca = getc(fa), cb = getc(fb);
		same = ca == cb;
		if (ca == EOF)
			break;
	}
	if (fa)
		fclose(fa);
	if (fb)
		fclose(fb);
	return same;
}

/* The whole main of a test that works in a scratch folder: makes dir
 * (test_tmpdir_make with name), runs the n steps in order, ends the folder
 * (test_tmpdir_done) and returns CHECK_DONE(); 1 when no folder was made. */
static inline int test_tmpdir_main(char *dir, size_t size, const char *name, check_step *const *steps, size_t n)
{
	if (test_tmpdir_make(dir, size, name))
		return 1;
	for (size_t i = 0; i < n; i++)
		steps[i]();
	test_tmpdir_done(dir);
	return CHECK_DONE();
}

#endif

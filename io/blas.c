/*
 * blas.c -- the BLAS/LAPACK builds loaded in this process (fm_blas.h).
 *
 * The loaded objects come from the dynamic loader's own list
 * (dl_iterate_phdr), each resolved to its real path, so a soname that the
 * alternatives system points elsewhere is seen where it really is.
 */
#define _GNU_SOURCE
#include "fm_blas.h"

#include <limits.h>
#include <link.h>
#include <stdio.h>
#include <stdlib.h> /* realpath */
#include <string.h>

#define MAX_BUILDS 8

/* The file names of BLAS/LAPACK implementations (prefixes).  liblapacke is an
 * interface to whatever LAPACK is loaded, not an implementation. */
static const char *const impl_prefix[] = {
    "libblas.",  "libblas64.",  "libblas64_.", "liblapack.", "liblapack64.", "liblapack64_.",
    "libopenblas", "libblis",   "libmkl_",     "libatlas.",  "libsatlas.",   "libtatlas.",
    "libflexiblas", "libcblas.", "libf77blas.", "libptf77blas.", "libptcblas."};

int fm_blas_build_of(const char *path, char *build, size_t n) {
  if (!path || !*path)
    return 0;
  const char *slash = strrchr(path, '/');
  const char *base = slash ? slash + 1 : path;
  int impl = 0;
  for (size_t i = 0; i < sizeof impl_prefix / sizeof *impl_prefix; i++)
    if (!strncmp(base, impl_prefix[i], strlen(impl_prefix[i])))
      impl = 1;
  if (!impl)
    return 0;
  size_t dirlen = slash ? (size_t)(slash - path) : 0;
  const char *dir = slash ? path : ".";
  if (!slash)
    dirlen = 1;
  /* Debian's netlib reference: <libdir>/blas/libblas.so.3 and
   * <libdir>/lapack/liblapack.so.3 are one implementation */
  const char *leaf = dir + dirlen;
  while (leaf > dir && leaf[-1] != '/')
    leaf--;
  size_t leaflen = (size_t)(dir + dirlen - leaf);
  if ((leaflen == 4 && !strncmp(leaf, "blas", 4)) || (leaflen == 6 && !strncmp(leaf, "lapack", 6)))
    snprintf(build, n, "%.*s{blas,lapack}", (int)(leaf - dir), dir);
  else
    snprintf(build, n, "%.*s", (int)dirlen, dir);
  return 1;
}

typedef struct {
  int nbuilds;
  char build[MAX_BUILDS][PATH_MAX];
  char objects[MAX_BUILDS][1024];
} loaded;

static void add(loaded *l, const char *build, const char *object) {
  int i = 0;
  while (i < l->nbuilds && strcmp(l->build[i], build))
    i++;
  if (i == l->nbuilds) {
    if (l->nbuilds == MAX_BUILDS)
      return;
    snprintf(l->build[i], sizeof l->build[i], "%s", build);
    l->objects[i][0] = '\0';
    l->nbuilds++;
  }
  size_t used = strlen(l->objects[i]);
  snprintf(l->objects[i] + used, sizeof l->objects[i] - used, "%s%s", used ? " " : "", object);
}

static int visit(struct dl_phdr_info *info, size_t size, void *data) {
  (void)size;
  char real[PATH_MAX], build[PATH_MAX];
  if (!info->dlpi_name || !*info->dlpi_name || !realpath(info->dlpi_name, real))
    return 0;
  if (fm_blas_build_of(real, build, sizeof build)) {
    const char *slash = strrchr(real, '/');
    add(data, build, slash ? slash + 1 : real);
  }
  return 0;
}

int fm_blas_builds(const char *linked_in, char *desc, size_t n) {
  loaded store, *l = &store; /* 40 kB on the stack: no allocation to fail */
  l->nbuilds = 0;
  if (linked_in)
    add(l, "linked into the executable", linked_in);
  dl_iterate_phdr(visit, l);
  int count = l->nbuilds;
  size_t used = 0;
  desc[0] = '\0';
  if (!count)
    snprintf(desc, n, "none");
  for (int i = 0; i < count && used < n; i++) {
    int w = snprintf(desc + used, n - used, "%s%s: %s", i ? "; " : "", l->build[i], l->objects[i]);
    used += w > 0 ? (size_t)w : 0;
  }
  return count;
}

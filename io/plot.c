/*
 * plot.c -- fm_plot (fm_plot.h): checks the file name, loads the PLplot
 * plugin (io/plot_plplot.c) on first use, draws under a temporary name and
 * renames it into place.
 */
#define _DEFAULT_SOURCE
#include "fm_plot.h"

#include "io_internal.h"

#include <dlfcn.h>
#include <stdint.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef int (*draw_fn)(const char *, const char *, const fm_panel *, int, int, int, int);

/* The plugin: FLEXMODAL_PLOT_MODULE if set, else the installed one, else the
 * build tree's. */
static draw_fn load(fm_error *err) {
  static draw_fn fn;
  if (fn)
    return fn;
  const char *env = getenv("FLEXMODAL_PLOT_MODULE");
  const char *tries[3] = {env, FM_PLOT_MODULE_INSTALLED, FM_PLOT_MODULE_BUILD};
  const char *why = "not found";
  for (int i = 0; i < 3; i++) {
    if (!tries[i] || access(tries[i], R_OK) != 0)
      continue;
    void *h = dlopen(tries[i], RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      why = dlerror();
      continue;
    }
    fn = (draw_fn)(uintptr_t)dlsym(h, "fm_plplot_draw");
    if (fn)
      return fn;
    why = "no fm_plplot_draw in it";
  }
  fm_fail(err, FM_ESYS, "cannot load the plotting module %s: %s", FM_PLOT_MODULE_INSTALLED, why);
  return NULL;
}

fm_status fm_plot(const char *path, const fm_panel *panels, int npanels, int ncols, int width,
                  int height, fm_error *err) {
  const char *dot = strrchr(path, '.'), *dev = NULL;
  if (dot && !strcmp(dot, ".png"))
    dev = "pngcairo";
  else if (dot && !strcmp(dot, ".svg"))
    dev = "svgcairo";
  if (!dev)
    return fm_fail(err, FM_EINPUT, "%s: plots are .png or .svg", path);
  draw_fn draw = load(err);
  if (!draw)
    return err->status;
  size_t len = strlen(path) + 64;
  char *tmp = malloc(len);
  if (!tmp)
    return fm_fail(err, FM_ESYS, "out of memory");
  /* A name of this process's own beside the target (two runs drawing the
   * same file must not take each other's temporary), created exclusively;
   * the extension stays last for the driver.  PLplot exits the process when
   * it cannot open its file: make sure it can. */
  int fd = -1;
  for (unsigned k = 0; fd < 0 && k < 100; k++) {
    snprintf(tmp, len, "%s.tmp.%ld.%u%s", path, (long)getpid(), k, dot);
    int rc = fm_tmp_track(tmp); /* a signal or exit while drawing removes it */
    if (rc != 0) {
      free(tmp);
      return rc == ENOMEM ? fm_fail(err, FM_ESYS, "out of memory")
                          : fm_fail(err, FM_ESYS, "too many temporaries");
    }
    fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0)
      fm_tmp_untrack(tmp);
    if (fd < 0 && errno != EEXIST)
      break;
  }
  if (fd < 0) {
    fm_status st = fm_fail(err, FM_ESYS, "%s: cannot write the plot: %s", path, strerror(errno));
    free(tmp);
    return st;
  }
  close(fd);
  draw(tmp, dev, panels, npanels, ncols, width, height);
  if (access(tmp, F_OK) != 0 || rename(tmp, path) != 0) {
    fm_status st = fm_fail(err, FM_ESYS, "%s: cannot write the plot: %s", path, strerror(errno));
    unlink(tmp);
    fm_tmp_untrack(tmp);
    free(tmp);
    return st;
  }
  fm_tmp_untrack(tmp);
  free(tmp);
  return FM_OK;
}

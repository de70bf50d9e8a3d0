/* io_internal.h -- helpers the io/ writers share; not installed. */
#ifndef FM_IO_INTERNAL_H
#define FM_IO_INTERNAL_H

#include "fm_base.h"

#include <cjson/cJSON.h>
#include <stdio.h>

/* Print root (then free it) as malloc'd text ending in a newline; NULL when
 * out of memory (root is freed either way). */
char *fm_json_finish(cJSON *root);
/* Close an open_memstream stream and return its buffer (NULL on failure,
 * the buffer freed): the buffer is final only after fclose. */
char *fm_memstream_finish(FILE *f, char **buf);

/* The registry of live temporaries (outset.c) that a signal or exit removes:
 * track a name (0; EMFILE when the registry is full, ENOMEM when out of
 * memory), untrack it once it is renamed or removed. */
int fm_tmp_track(const char *path);
void fm_tmp_untrack(const char *path);

/* Read one line of f into buf (size bytes, the newline and a CR before it
 * dropped) and count it in *lineno: 1; 0 at the end of the file; -1 with
 * "NAME:LINE: ..." in err for a NUL byte or a line of size - 1 characters or
 * more (size - 2 is the longest accepted), where reading stops. */
int fm_text_line(FILE *f, char *buf, size_t size, const char *name, int *lineno, fm_error *err);

#endif

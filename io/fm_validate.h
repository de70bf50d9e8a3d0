/*
 * fm_validate.h -- the paper's comparisons in one report: Tables 2 and 4
 * (ours, paper, difference), the cable-effect index chi of Eq. 37 for the
 * three materials and five modes (Fig. 5), the empirical formula of Eq. 36,
 * and the ANSYS, ADAMS and experimental values with the relative errors the
 * paper states, recomputed.  The paper's numbers come from one data file
 * (tests/data/paper_reference.csv, installed as share/flexmodal/), each
 * with its table or section; the six cases from the decks in meshes/.
 */
#ifndef FM_VALIDATE_H
#define FM_VALIDATE_H

#include "fm_base.h"
#include "fm_io.h"

typedef enum {
  FM_V_OK = 0,       /* agrees to the printed precision */
  FM_V_OFF = 1,      /* leaves the printed precision: a failure */
  FM_V_KNOWN = 2,    /* the printed value REFERENCE.md notes as off */
  FM_V_INFO = 3      /* a comparison reported, not a precision check */
} fm_vstatus;

typedef struct {
  char section[64]; /* where the paper's number is: "Table 2", "Eq. 36", "Sect. 6" ... */
  char what[96];    /* the quantity, e.g. "steel, cables, mode 3 [Hz]" */
  double ours;      /* computed here */
  double paper;     /* the paper's value (NAN if it prints none) */
  double rel;       /* (ours - paper) / paper (NAN if no paper value) */
  fm_vstatus status;
  char note[160];
} fm_vrow;

typedef struct {
  int n, cap;
  fm_vrow *rows;
  int failures;        /* rows with FM_V_OFF */
  int oom;             /* 1 if a row could not be stored (out of memory) */
  double fe[6][5];     /* FE frequencies of the six cases, Hz: steel, copper, aluminium x
                          (no cable, cables), modes 1-5 */
  double chi[3][5];    /* Eq. 37 per material and mode */
} fm_validation;

extern const char *const FM_CASES[6];    /* "steel_nocable", "steel_cable", ... */
extern const char *const FM_MATERIALS[3]; /* "steel", "copper", "aluminium" */

/* Run the comparisons: decks from meshes_dir, the paper's numbers from
 * ref_csv.  FM_EINPUT if a file is missing or malformed (FILE:LINE), or the
 * reference data has no rows. */
fm_status fm_validate(const char *meshes_dir, const char *ref_csv, fm_validation **out,
                      fm_error *err);
void fm_validation_free(fm_validation *v);
/* Parse reference data from len bytes at buf without running anything (the
 * fuzz harness's entry): FM_OK and the number of data rows, or FM_EINPUT with
 * "name:LINE: ..." */
fm_status fm_refdata_check_mem(const char *name, const char *buf, size_t len, int *nrows,
                               fm_error *err);
char *fm_render_validation(const fm_validation *v, fm_format fmt);

#endif

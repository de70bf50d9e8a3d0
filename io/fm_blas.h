/*
 * fm_blas.h -- which BLAS and LAPACK builds this process computes with.
 *
 * Debian installs several BLAS/LAPACK implementations side by side (the
 * netlib reference in <libdir>/blas and <libdir>/lapack, OpenBLAS in
 * <libdir>/openblas-{serial,pthread,openmp}) and picks one per soname through
 * the alternatives system.  A process that ends up with pieces of two of them
 * (one variant's libopenblas.so.0 under another's libblas.so.3) fails with a
 * symbol lookup error, or worse, runs with two thread pools and two sets of
 * kernels.  flexmodal links only the generic sonames (liblapacke.so.3,
 * liblapack.so.3, libblas.so.3), never libopenblas.so.0 and never a RUNPATH
 * into one variant's directory, so every library in the process resolves
 * BLAS and LAPACK through the same names; the command links one OpenBLAS
 * statically.  These functions let a program (and the test suite) check that
 * what is loaded is one build.
 */
#ifndef FM_BLAS_H
#define FM_BLAS_H

#include <stddef.h>

/* The build a shared object belongs to, when it is a BLAS, LAPACK or OpenBLAS
 * implementation (libblas*, liblapack.* but not liblapacke, libopenblas*,
 * libblis*, libmkl_*, libatlas-style, libflexiblas*).  path is the object's
 * real path (symlinks resolved).  The build is its directory, except that
 * Debian's reference directories <libdir>/blas and <libdir>/lapack are one
 * build, "<libdir>/{blas,lapack}".  Returns 1 and writes the build's name to
 * build[0..n) when the object is such an implementation, else 0. */
int fm_blas_build_of(const char *path, char *build, size_t n);

/* The number of distinct BLAS/LAPACK builds in this process: every loaded
 * shared object that fm_blas_build_of recognises, plus one for linked_in when
 * it is not NULL (a description of a BLAS the caller knows is linked into its
 * executable statically, e.g. "OpenBLAS (static, serial)"; a static BLAS is a
 * build of its own, so any shared one beside it makes two).  desc[0..n) gets
 * a one-line description: each build and its objects, "none" when there are
 * none.  0 means no BLAS is loaded yet; 1 is the only healthy answer for a
 * program that computes. */
int fm_blas_builds(const char *linked_in, char *desc, size_t n);

#endif

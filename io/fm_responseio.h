/*
 * fm_responseio.h -- the frequency response (fm_response.h) as a figure:
 * the Bode diagram of the exact and the reduced response with the reduced
 * model's error, and the pole-zero map.
 */
#ifndef FM_RESPONSEIO_H
#define FM_RESPONSEIO_H

#include "fm_response.h"

/* Draw r into path (.png or .svg, fm_plot.h; written under a temporary name
 * and renamed): four panels, magnitude (dB) and phase (degrees, wrapped to
 * [-270, 90)) against log frequency (Hz), exact and reduced on one panel;
 * the relative magnitude error (log) with the band edge and 1 % marked; the
 * pole-zero map in rad/s (the reduced model's poles, the exact zeros known
 * for the pair; the upper half-plane, Im s on a log axis: the conjugates
 * mirror it, a rigid double pole at 0 is named in the title).  in and out are
 * the pair's names, for the titles.
 * FM_EINPUT for an unknown extension, FM_ESYS if it cannot be written. */
fm_status fm_plot_response(const fm_response *r, const char *in, const char *out, const char *path,
                           fm_error *err);

#endif

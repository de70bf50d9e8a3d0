/* element.c -- cubic Hermite Euler-Bernoulli beam element matrices. */
#include "fm_fem.h"

void fm_element_stiffness(double h, double ei, double ke[16]) {
  const double c = ei / (h * h * h), h2 = h * h;
  const double k[16] = {12,     6 * h,  -12,    6 * h,  6 * h, 4 * h2,  -6 * h, 2 * h2,
                        -12,    -6 * h, 12,     -6 * h, 6 * h, 2 * h2, -6 * h, 4 * h2};
  for (int i = 0; i < 16; i++)
    ke[i] = c * k[i];
}

void fm_element_mass(double h, double rho, double me[16]) {
  const double c = rho * h / 420.0, h2 = h * h;
  const double m[16] = {156,     22 * h,  54,      -13 * h, 22 * h, 4 * h2,  13 * h, -3 * h2,
                        54,      13 * h,  156,     -22 * h, -13 * h, -3 * h2, -22 * h, 4 * h2};
  for (int i = 0; i < 16; i++)
    me[i] = c * m[i];
}

#pragma once
// Bracketed scalar root finding shared by the equilibrium search and the marching solve.

namespace grainbridge::continuum {

// Root of f in [a, b] with f(a) = fa and f(b) = fb of opposite signs: regula falsi with the
// Illinois modification (the retained end's value is halved when the same end is kept twice),
// until the bracket is narrower than rel_tol * b. Returns a point where f vanishes exactly, or
// the midpoint of the final bracket.
template <class F>
double illinois_root(F f, double a, double fa, double b, double fb, double rel_tol) {
  int side = 0;
  for (int k = 0; k < 200 && b - a > rel_tol * b; ++k) {
    const double c = (fa * b - fb * a) / (fa - fb);
    const double fc = f(c);
    if (fc == 0.0) return c;
    if ((fc < 0.0) == (fa < 0.0)) {
      a = c;
      fa = fc;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c;
      fb = fc;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace grainbridge::continuum

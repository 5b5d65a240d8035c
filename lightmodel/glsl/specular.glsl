
// lm_specular(V, R, ns, zero_pow)
//   max(V.R, 0)^ns for unit V and R, from q = |V - R|^2 = 2h (h = 1 - V.R exactly
//   for unit vectors, and accurate where V.R is within a few ulp of 1, unlike
//   1 - dot(V, R)). Three forms, chosen per variant (lightmodel.shaders.key): from ns
//   (lightmodel.tolerance.needs_precise_specular), and the dot form for VTK's material:
//
//   LM_SPECULAR_PRECISE (ns >~ 5000): as safemath.specular_factor, exp2(ns * log2(1 - h)).
//   GLSL has no log1p, and log2 near 1 may err by 2^-21 absolute (GLSL's bound;
//   llvmpipe's ~1e-7: a relative ~ns * 1e-7 on the factor, 7 % at ns = 1e6), so
//   below h = 1/32 log2(1 - h) comes from the series -(h + h^2/2 + h^3/3) / ln 2
//   (truncation < h^4/4, which moves the factor by < ns h^4 / 4 < 2e-4 wherever
//   the factor is not negligible, ns h < 25). Above it log2(1 - h) loses nothing
//   that matters (ns < 800 there). Both are computed and selected: branches cost
//   both sides on llvmpipe. Measured (tests/test_shaders.py, float32
//   transcription): error < 1e-4 for ns from 0 to 1e6; rendered highlights within
//   1/255 of lm.shade up to ns = 1e6 (tests/backends/test_shader.py).
//
//   LM_SPECULAR_DOT (VTK's material: ns is VTK's specularPower, which vtkProperty clamps
//   to 128): pow(V.R, ns) from the dot product itself, VTK's own arithmetic (its
//   dot(reflect(...), V)). Rounding V.R near 1 errs by a few ulp of 1, which moves the factor
//   at the peak by about ns * 3 * 6e-8 (2.3e-5, 0.006 of a display level, at ns = 128) on
//   top of pow's own error (below). Cheaper than the q form: measured on llvmpipe
//   (callgrind, lightmodel.tools.bench.terms), 1.3 % of VTK's cost at 8 lights.
//
//   otherwise: pow(1 - q/2, ns), which errs by at most
//   lightmodel.tolerance.pow_specular_error(ns) (< half a display level below
//   ns ~ 5000; 0.013 level at ns = 128). Its argument is in (0, 1] wherever
//   q < 2 (1 - q/2 is exact there, Sterbenz), so pow is defined; the max keeps
//   the discarded side (q >= 2) defined too, and pow(x > 0, 0) = 1.
//
//   q >= 2 (V.R <= 0) gives zero_pow: 0, or 1 when ns = 0 (0^0 = 1); the caller
//   computes it once. pow(0, y) is never evaluated for the result.
//   The eye exactly at the point (V = 0) is handled once per fragment by the
//   caller (lm_Vmask): V = 0 gives h = 1/2 (the dot form: V.R = 0, zero_pow) and a factor
//   of 1 when ns = 0, as the model wants, and the caller zeroes the term for ns > 0.

float lm_specular(vec3 V, vec3 R, float ns, float zero_pow)
{
#ifdef LM_SPECULAR_DOT
  float c = dot(V, R);
  return (c > 0.0) ? pow(max(c, 1e-30), ns) : zero_pow;
#else
  vec3 d = V - R;
  float q = dot(d, d);  // 2h
#ifdef LM_SPECULAR_PRECISE
  // log2(1 - h) = log2(1 - q/2)
  float series = -q * (0.72134752 + q * (0.18033688 + q * 0.060112293));
  float l2 = (q < 0.0625) ? series : log2(max(1.0 - 0.5 * q, 1e-30));
  return (q < 2.0) ? exp2(ns * l2) : zero_pow;
#else
  return (q < 2.0) ? pow(max(1.0 - 0.5 * q, 1e-30), ns) : zero_pow;
#endif
#endif
}

// lm_lobe(N, L, V, NdotL, ns, zero_pow)
//   The specular factor of one light, N.L = NdotL != 0: the one place of the rule of the
//   specular vectors (lightmodel.model._lobe_argument is the NumPy side). Phong (default):
//   max(V.R, 0)^ns with R = 2(N.L)N - L; R is the same for N and -N, so one factor serves both
//   sides. LM_BLINN: max(N'.H, 0)^ns with H = unit(L + V) and N' the side N.L lights (N where
//   N.L > 0, -N where N.L < 0: Gouraud sums both sides at once); lm_specular's q = |N' - H|^2 =
//   2(1 - N'.H), exact for unit vectors. L + V = 0 (no half vector) gives N'.H = 0: zero_pow.

#ifdef LM_BLINN
float lm_lobe(vec3 N, vec3 L, vec3 V, float NdotL, float ns, float zero_pow)
{
  vec3 H = lm_normalize(L + V);
  return (dot(H, H) > 0.0) ? lm_specular(H, (NdotL < 0.0) ? -N : N, ns, zero_pow) : zero_pow;
}
#else
float lm_lobe(vec3 N, vec3 L, vec3 V, float NdotL, float ns, float zero_pow)
{
  return lm_specular(V, 2.0 * NdotL * N - L, ns, zero_pow);
}
#endif

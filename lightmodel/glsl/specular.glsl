
// lm_specular(V, R, ns)
//   max(V.R, 0)^ns for unit V and R, from h = |V - R|^2 / 2 (= 1 - V.R exactly
//   for unit vectors, and accurate where V.R is within a few ulp of 1), as
//   exp2(ns * log2(1 - h)).
//   Accuracy: log2 near 1 has an absolute error of ~1e-7 on llvmpipe (and
//   1 - h rounds by 3e-8), which moves the factor by a relative ~ns * 1e-7:
//   negligible (< 1e-3 of a highlight) for ns <= 4096, 7 % at ns = 1e6. So
//   above ns = 4096 (a uniform, hence coherent, branch) log2(1 - h) is taken
//   from the series h + h^2/2 + h^3/3 + h^4/4 below h = 1/16 (truncation
//   < h^5/5, which moves the factor by < ns h^5/5 < 1e-4 where ns h < 25,
//   i.e. wherever the factor exceeds 1e-11), and the error falls to
//   ~ sqrt(ns) eps, as on the NumPy side. GLSL has no log1p; 1/ln 2 is folded
//   into the coefficients.
//   h >= 1 (V.R <= 0) gives 0, or 1 when ns = 0 (0^0 = 1). GLSL pow is never
//   called: it is undefined for x < 0, and for x = 0 with y <= 0.
//   The eye exactly at the point (V = 0) is handled once per fragment by the
//   caller (lm_Vmask): V = 0 gives h = 1/2 and exp2(0) = 1 when ns = 0, as the
//   model wants, and the caller zeroes the term for ns > 0.

float lm_specular(vec3 V, vec3 R, float ns, float zero_pow)
{
  vec3 d = V - R;
  float q = dot(d, d);  // 2h
  // log2(1 - h) = log2(1 - q/2)
  float series = -q * (0.72134752 + q * (0.18033688 + q * 0.060112293));
  float l2 = (q < 0.0625) ? series : log2(max(1.0 - 0.5 * q, 1e-30));
  return (q < 2.0) ? exp2(ns * l2) : zero_pow;
}


// lm_log1p_neg(h)   log(1 - h) for h in [0, 1), accurate for small h (GLSL has no
//                   log1p): a series below 1/16, log(1 - h) above, where
//                   1 - h is exact enough (relative error of the result < 2 eps).
// lm_specular(V,R)  max(V.R, 0)^ns from h = |V - R|^2 / 2 (= 1 - V.R for unit V, R)
//                   as exp(ns * log1p(-h)): float32 error ~ sqrt(ns) eps near the
//                   peak instead of ns eps; 0^0 = 1; V = 0 (eye at the point) means
//                   V.R = 0. GLSL pow is never called: it is undefined for x < 0,
//                   and for x = 0 with y <= 0.

float lm_log1p_neg(float h)
{
  if (h < 0.0625)
  {
    // -(h + h^2/2 + ... + h^8/8): truncation error < h^9/9 < 2e-12
    return -h * (1.0 + h * (1.0 / 2.0 + h * (1.0 / 3.0 + h * (1.0 / 4.0 + h * (1.0 / 5.0
      + h * (1.0 / 6.0 + h * (1.0 / 7.0 + h * (1.0 / 8.0))))))));
  }
  return log(1.0 - h);
}

float lm_specular(vec3 V, vec3 R, float ns)
{
  if (dot(V, V) == 0.0)
  {
    return (ns == 0.0) ? 1.0 : 0.0;
  }
  vec3 d = V - R;
  float h = 0.5 * dot(d, d);
  if (h >= 1.0)
  {
    return (ns == 0.0) ? 1.0 : 0.0;
  }
  return exp(ns * lm_log1p_neg(h));
}

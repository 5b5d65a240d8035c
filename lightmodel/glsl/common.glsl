// lightmodel: safe maths, mirroring lightmodel/safemath.py term by term.
//
// lm_normalize      unit vector, exactly zero for a zero vector (normalize(0) is
//                   undefined in GLSL), scaled by the largest component first so
//                   squaring can neither overflow nor underflow.
// lm_log1p_neg(h)   log(1 - h) for h in [0, 1), accurate for small h (GLSL has no
//                   log1p): a series below 1/16, log(1 - h) above, where
//                   1 - h is exact enough (relative error of the result < 2 eps).
// lm_specular(V,R)  max(V.R, 0)^ns from h = |V - R|^2 / 2 (= 1 - V.R for unit V, R)
//                   as exp(ns * log1p(-h)): float32 error ~ sqrt(ns) eps near the
//                   peak instead of ns eps; 0^0 = 1; V = 0 (eye at the point) means
//                   V.R = 0. pow() is never called: it is undefined for x < 0, and
//                   for x = 0 with y <= 0.

vec3 lm_normalize(vec3 v)
{
  float s = max(max(abs(v.x), abs(v.y)), abs(v.z));
  if (s == 0.0)
  {
    return vec3(0.0);
  }
  v /= s;
  return v * inversesqrt(max(dot(v, v), 1.0));
}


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

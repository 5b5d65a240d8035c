
// The sRGB transfer functions (IEC 61966-2-1), as colour-science's eotf_sRGB and
// eotf_inverse_sRGB (lightmodel.color), for color_space="linear": the per-fragment scalar
// colour is decoded, the clamped result encoded. pow's bases are kept positive by max()
// (the linear segment is selected below the thresholds).

vec3 lm_srgb_to_linear(vec3 c)
{
  vec3 hi = pow((max(c, vec3(0.04045)) + 0.055) / 1.055, vec3(2.4));
  return mix(hi, c / 12.92, lessThanEqual(c, vec3(0.04045)));
}

vec3 lm_linear_to_srgb(vec3 c)
{
  vec3 hi = 1.055 * pow(max(c, vec3(0.0031308)), vec3(1.0 / 2.4)) - 0.055;
  return mix(hi, 12.92 * c, lessThanEqual(c, vec3(0.0031308)));
}

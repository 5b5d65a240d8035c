
// Fall-off of point and spot lights, mirroring lightmodel/model.py (VTK's positional lights,
// vtkOpenGLPolyDataMapper): included only where a light needs it.
//
// lm_attenuation(toL, L, a)
//   1 / (a0 + a1 d + a2 d^2) at the distance d = |toL| (computed as toL . L, L = unit(toL):
//   no second square root), and 0 where the denominator is not positive (a0 = 0 with the
//   light on the point); an overflowing denominator gives 1/inf = 0, as the limit.
// lm_spot(L, axis, cone)
//   cone = (cos(cone angle), exponent). cd = -L . axis is the cosine between the axis and the
//   direction from the light to the point: (cd)^exponent where cd >= cos(cone angle) (a hard
//   edge, as VTK), 0 outside. Inside the cone cd >= cos(cone angle) > 0 (cone angles are
//   below 90 degrees), so pow's base is positive; the max() keeps it so for any input.

float lm_attenuation(vec3 toL, vec3 L, vec3 a)
{
  float d = dot(toL, L);
  float den = a.x + d * (a.y + d * a.z);
  return (den > 0.0) ? 1.0 / den : 0.0;
}

float lm_spot(vec3 L, vec3 axis, vec2 cone)
{
  float cd = -dot(L, axis);
  return (cd >= cone.x) ? pow(max(cd, 1e-30), cone.y) : 0.0;
}

// lightmodel: safe maths, mirroring lightmodel/safemath.py term by term.
//
// lm_normalize      unit vector, exactly zero for a zero vector (normalize(0) is
//                   undefined in GLSL), scaled by the largest component first so
//                   squaring can neither overflow nor underflow.
// (specular.glsl, included only where a specular term exists, has the rest)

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

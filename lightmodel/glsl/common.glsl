// lightmodel: safe maths, mirroring lightmodel/safemath.py.
//
// lm_normalize   unit vector, exactly zero for a zero vector (GLSL's normalize(0)
//                is undefined: NaN on some drivers). In float32 the squared length
//                underflows below |v| ~ 1e-19 and overflows above ~ 1e19, so such
//                vectors count as zero here (the NumPy side, which scales by the
//                largest component first, keeps them). View-space positions,
//                interpolated normals and light vectors are far inside that range;
//                the scaled form cost 4 % of an 8-light frame on llvmpipe.
// (specular.glsl, included only where a specular term exists, has the rest)

vec3 lm_normalize(vec3 v)
{
  float l2 = dot(v, v);
  return (l2 > 0.0) ? v * inversesqrt(l2) : vec3(0.0);
}

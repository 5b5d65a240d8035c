//VTK::Light::Impl
#ifndef LM_UNLIT
  {
  // lightmodel: Gouraud: per-vertex light sums, interpolated, picked per side and
  // combined with the colour c per fragment, clamped per fragment.
#ifdef LM_DIFFUSE
  vec3 D = gl_FrontFacing ? lm_Df : lm_Db;
#else
  vec3 D = vec3(0.0);
#endif
#ifdef LM_SPECULAR
  vec3 S = gl_FrontFacing ? lm_Sf : lm_Sb;
#else
  vec3 S = vec3(0.0);
#endif
#ifdef LM_HEMI
  vec3 A = gl_FrontFacing ? lm_Af : lm_Ab;
#endif
#include <combine>
#include <finish_fs>
  }
#endif

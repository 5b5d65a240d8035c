//VTK::Light::Impl
#ifndef LM_UNLIT
  {
  // lightmodel: Gouraud: per-vertex light sums, interpolated, picked per side and
  // combined with the colour c per fragment, clamped per fragment.
#ifdef LM_DIFFUSE
#ifdef LM_ONE_SIDE
  vec3 D = lm_Df;  // back faces culled: the side drawn
#else
  vec3 D = gl_FrontFacing ? lm_Df : lm_Db;
#endif
#else
  vec3 D = vec3(0.0);
#endif
#ifdef LM_SPECULAR
#ifdef LM_ONE_SIDE
  vec3 S = lm_Sf;  // back faces culled: the side drawn
#else
  vec3 S = gl_FrontFacing ? lm_Sf : lm_Sb;
#endif
#else
  vec3 S = vec3(0.0);
#endif
#ifdef LM_HEMI
#ifdef LM_ONE_SIDE
  vec3 A = lm_Af;  // back faces culled: the side drawn
#else
  vec3 A = gl_FrontFacing ? lm_Af : lm_Ab;
#endif
#endif
#include <combine>
#include <finish_fs>
  }
#endif

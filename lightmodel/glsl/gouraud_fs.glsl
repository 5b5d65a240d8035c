//VTK::Light::Impl
#ifndef LM_UNLIT
  {
#if defined(LM_LIT) || defined(LM_HEMI)
#if defined(LM_UNIFORM_C) && !defined(LM_BACK_C)
#define LM_SUMMED 1
#endif
#endif
#ifdef LM_SUMMED
  // lightmodel: Gouraud where VTK's colour is the property's alone (its colour code reads the
  // uniform diffuse colour, and no backface property: c = 1 on every fragment): the intensity
  // summed per vertex (gouraud_sum_vs.glsl), interpolated, picked per side, clamped.
#ifdef LM_ONE_SIDE
  vec3 lm_rgb = lm_If;  // back faces culled: the side drawn
#else
  vec3 lm_rgb = gl_FrontFacing ? lm_If : lm_Ib;
#endif
#else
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
#endif
#include <finish_fs>
  }
#endif

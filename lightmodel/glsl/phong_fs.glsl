//VTK::Light::Impl
#ifndef LM_UNLIT
  {
  // lightmodel: ${mode} lighting per fragment, in view coordinates (eye at the origin),
  // after VTK's own code (kept, unused): VTK's normal, colours and render passes stay.
  vec3 P = vertexVC.xyz;
#ifdef LM_SHADING_FLAT
  // flat: the face normal from screen-space derivatives, towards the viewer;
  // VTK's normal where there is no face (lines, points)
  vec3 N = lm_normalize(cross(lm_dPdx, lm_dPdy));
  if ((lm_parallel != 0) ? (N.z < 0.0) : (dot(N, P) > 0.0)) { N = -N; }
  if (dot(N, N) == 0.0) { N = lm_normalize(normalVCVSOutput); }
#elif defined(LM_UNIT_N) && !defined(LM_HEMI)
  // VTK's normal, two-sided, as VTK normalised it (LM_UNIT_N: its Normal::Impl has the line):
  // unit, or NaN for a zero normal, which every N.L > 0 test below rejects (only the
  // hemisphere lights read N untested). A second normalisation cost 5 % of a 1-light frame.
  vec3 N = normalVCVSOutput;
#else
  vec3 N = lm_normalize(normalVCVSOutput);  // VTK's normal, two-sided
#endif
  vec3 V = (lm_parallel != 0) ? vec3(0.0, 0.0, 1.0) : lm_normalize(-P);
  vec3 D = vec3(0.0);
  vec3 S = vec3(0.0);
  vec3 L;
  float NdotL;
#ifdef LM_HEMI
  vec3 A = vec3(0.0);
#endif
#include <hemi>
#include <shadows_fs>
#include <specular_setup>
#ifndef LM_LIT
  // no diffuse or specular light in this scene
#endif
${lights}
#include <specular_mask>
#include <combine>
#include <finish_fs>
  }
#endif

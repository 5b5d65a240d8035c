  // lightmodel: Gouraud lighting per vertex, in view coordinates, both sides
  // (front: N, back: -N; R = 2(N.L)N - L is the same for both), or the one side drawn
  // (LM_ONE_SIDE: back faces culled).
  normalVCVSOutput = lm_NormalMatrix * normalMC;
  vec3 P = vertexVCVSOutput.xyz;  // MCVCMatrix is affine: w = 1
  vec3 N = lm_normalize(normalVCVSOutput);
#ifdef LM_ONE_SIDE
  // back faces culled: every face drawn is a front face as GL winds it, so one side is lit,
  // the outer (N), or the inner (-N) where the actor's matrix mirrors (glsl/mirror_fs.glsl)
  if (lm_mirror != 0) { N = -N; }
#endif
  vec3 V = (lm_parallel != 0) ? vec3(0.0, 0.0, 1.0) : lm_normalize(-P);
  vec3 Df = vec3(0.0);
#ifndef LM_ONE_SIDE
  vec3 Db = vec3(0.0);
#endif
  vec3 Sf = vec3(0.0);
#ifndef LM_ONE_SIDE
  vec3 Sb = vec3(0.0);
#endif
  vec3 L;
  float NdotL;
#ifdef LM_HEMI
  vec3 Af = vec3(0.0);
#ifndef LM_ONE_SIDE
  vec3 Ab = vec3(0.0);
#endif
#endif
#include <hemi>
#include <specular_setup>
${lights}
#include <specular_mask>
#include <gouraud_write_vs>
#include <gouraud_sum_vs>

  // lightmodel: Gouraud lighting per vertex, in view coordinates, both sides
  // (front: N, back: -N; R = 2(N.L)N - L is the same for both).
  normalVCVSOutput = lm_NormalMatrix * normalMC;
  vec3 P = vertexVCVSOutput.xyz;  // MCVCMatrix is affine: w = 1
  vec3 N = lm_normalize(normalVCVSOutput);
  vec3 V = (lm_parallel != 0) ? vec3(0.0, 0.0, 1.0) : lm_normalize(-P);
  vec3 Df = vec3(0.0);
  vec3 Db = vec3(0.0);
  vec3 Sf = vec3(0.0);
  vec3 Sb = vec3(0.0);
  vec3 L;
  float NdotL;
#ifdef LM_HEMI
  vec3 Af = vec3(0.0);
  vec3 Ab = vec3(0.0);
#endif
#include <hemi>
#include <specular_setup>
${lights}
#include <specular_mask>
#include <gouraud_write_vs>

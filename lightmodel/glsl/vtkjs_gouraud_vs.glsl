//VTK::Light::Impl
#if __VERSION__ >= 300
  {
  vec3 Df = vec3(0.0);
  vec3 Db = vec3(0.0);
  vec3 Sf = vec3(0.0);
  vec3 Sb = vec3(0.0);
#ifdef LM_VS_NORMALS
  // lightmodel: ${mode} lighting per vertex in view coordinates, both sides (front: N, back:
  // -N), on vtk.js's normal and position (its MCVCMatrix carries the coordinate shift)
  vec3 P = vertexVCVSOutput.xyz;
  vec3 N = lm_normalize(normalVCVSOutput);
  vec3 V = (lm_parallel != 0) ? vec3(0.0, 0.0, 1.0) : lm_normalize(-P);
  vec3 L;
  float NdotL;
${arrays}
#include <specular_setup>
${lights}
#include <specular_mask>
#endif
  // (without point normals, or in vtk.js's unlit program, nothing is lit here)
#include <gouraud_write_vs>
  }
#endif

//LM::Light::Impl
  {
  // lightmodel: ${mode} lighting per fragment in view coordinates (eye at the origin), in place
  // of vtk.js's lighting code (vtkjs_light_fs): its normal, position and colours are what is lit.
  vec3 P = vertexVC.xyz;
#ifdef LM_SHADING_FLAT
  // flat: the face normal from screen-space derivatives (flat_fs), towards the viewer;
  // vtk.js's normal where there is no face (lines, points)
  vec3 N = lm_normalize(cross(lm_dPdx, lm_dPdy));
  if ((lm_parallel != 0) ? (N.z < 0.0) : (dot(N, P) > 0.0)) { N = -N; }
  if (dot(N, N) == 0.0) { N = lm_normalize(normalVCVSOutput); }
#else
  vec3 N = lm_normalize(normalVCVSOutput);  // vtk.js's normal, two-sided
#endif
  vec3 V = (lm_parallel != 0) ? vec3(0.0, 0.0, 1.0) : lm_normalize(-P);
  vec3 D = vec3(0.0);
  vec3 S = vec3(0.0);
  vec3 L;
  float NdotL;
${arrays}
#include <specular_setup>
${lights}
#include <specular_mask>
#ifdef LM_VTK_MATERIAL
  // vtk.js keeps the coefficients apart from the colours (VTK premultiplies them)
  ambientColor *= ambient;
  diffuseColor *= diffuse;
#ifdef LM_SPECULAR
  specularColor *= specular;
#endif
#else
${scalar_colour}
#endif
#include <combine>
  gl_FragData[0] = vec4(clamp(lm_rgb, 0.0, 1.0), opacity);
  }

//VTK::Light::Impl
#ifndef LM_UNLIT
  {
  // lightmodel: ${mode} lighting per fragment, in view coordinates (eye at the origin),
  // after VTK's own code (kept, unused): VTK's normal, colours and render passes stay.
  vec3 P = vertexVC.xyz;
${normal}
  vec3 V = (lm_parallel != 0) ? vec3(0.0, 0.0, 1.0) : lm_normalize(-P);
  vec3 D = vec3(0.0);
  vec3 S = vec3(0.0);
  vec3 L;
  float NdotL;
${shadows}${spec_setup}${lights}
${spec_mask}  vec3 lm_rgb = ${combine};
${finish}
  }
#endif

  // lightmodel: ${mode} lighting per fragment, in view coordinates (eye at the origin)
  vec3 P = vertexVC.xyz;
${normal}
  vec3 V = (lm_parallel != 0) ? vec3(0.0, 0.0, 1.0) : lm_normalize(-P);
  vec3 D = vec3(0.0);
  vec3 S = vec3(0.0);
  vec3 L;
  float NdotL;
${spec_setup}${lights}
${spec_mask}  vec3 lm_rgb = ${combine};
${finish}

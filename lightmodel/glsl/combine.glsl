  // I = c (ka ΣLa·i + kd D) + ks S with the terms this variant has (clamped by finish_fs)
#ifdef LM_VTK_MATERIAL
  // VTK's per-fragment colours carry c (and the backface property, textures and edges)
#if defined(LM_AMBIENT) && defined(LM_DIFFUSE) && defined(LM_SPECULAR)
  vec3 lm_rgb = ambientColor * lm_La + diffuseColor * D + specularColor * S;
#elif defined(LM_AMBIENT) && defined(LM_DIFFUSE)
  vec3 lm_rgb = ambientColor * lm_La + diffuseColor * D;
#elif defined(LM_AMBIENT) && defined(LM_SPECULAR)
  vec3 lm_rgb = ambientColor * lm_La + specularColor * S;
#elif defined(LM_AMBIENT)
  vec3 lm_rgb = ambientColor * lm_La;
#elif defined(LM_DIFFUSE) && defined(LM_SPECULAR)
  vec3 lm_rgb = diffuseColor * D + specularColor * S;
#elif defined(LM_DIFFUSE)
  vec3 lm_rgb = diffuseColor * D;
#elif defined(LM_SPECULAR)
  vec3 lm_rgb = specularColor * S;
#else
  vec3 lm_rgb = vec3(0.0);
#endif
#else
  // the material as uniforms, times the scalar colour c (lm_c, see color_fs)
#if defined(LM_AMBIENT) && defined(LM_DIFFUSE) && defined(LM_SPECULAR)
  vec3 lm_rgb = lm_c * (lm_kaLa + lm_kd * D) + lm_ks * S;
#elif defined(LM_AMBIENT) && defined(LM_DIFFUSE)
  vec3 lm_rgb = lm_c * (lm_kaLa + lm_kd * D);
#elif defined(LM_AMBIENT) && defined(LM_SPECULAR)
  vec3 lm_rgb = lm_c * (lm_kaLa) + lm_ks * S;
#elif defined(LM_AMBIENT)
  vec3 lm_rgb = lm_c * (lm_kaLa);
#elif defined(LM_DIFFUSE) && defined(LM_SPECULAR)
  vec3 lm_rgb = lm_c * (lm_kd * D) + lm_ks * S;
#elif defined(LM_DIFFUSE)
  vec3 lm_rgb = lm_c * (lm_kd * D);
#elif defined(LM_SPECULAR)
  vec3 lm_rgb = lm_ks * S;
#else
  vec3 lm_rgb = vec3(0.0);
#endif
#endif

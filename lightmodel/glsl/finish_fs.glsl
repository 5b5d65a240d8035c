#ifdef LM_LINEAR
  lm_rgb = lm_linear_to_srgb(clamp(lm_rgb, 0.0, 1.0));  // linear light -> sRGB, per fragment
#endif
#if defined(LM_EDGES) && !defined(LM_VTK_MATERIAL)
  lm_rgb = mix(lm_rgb, edgeColor, emix * edgeOpacity);  // (VTK's colours already carry the edges)
#endif
  fragOutput0 = vec4(clamp(lm_rgb, 0.0, 1.0), opacity);

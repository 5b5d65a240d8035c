${encode}#ifdef LM_EDGES
  lm_rgb = mix(lm_rgb, edgeColor, emix * edgeOpacity);
#endif
  fragOutput0 = vec4(clamp(lm_rgb, 0.0, 1.0), opacity);

#if defined(LM_LIT) && (defined(LM_SH_DIR) || defined(LM_SH_PT) || defined(LM_SH_FO))
  // per light array, VTK's shadow factor of each light where its shadow pass ran (LM_SHADOWS);
  // LM_SH_<array> names each light's factor (1.0: a light without shadow map). Without the pass
  // there are no factors at all (the light blocks test LM_SHADOWS too), rather than an array of
  // 1.0 left for the compiler to fold (it does on llvmpipe: the same instruction count).
#ifdef LM_SHADOWS
#define LM_SHADOW_FACTOR(factor) factor.r
#ifdef LM_SH_DIR
  float lm_dir_sh[LM_N_DIR] = float[LM_N_DIR](LM_SH_DIR);
#endif
#ifdef LM_SH_PT
  float lm_pt_sh[LM_N_PT] = float[LM_N_PT](LM_SH_PT);
#endif
#ifdef LM_SH_FO
  float lm_fo_sh[LM_N_FO] = float[LM_N_FO](LM_SH_FO);
#endif
#endif
#endif

#ifdef LM_HEMI
  // ${n_hemi} hemisphere light(s): ${A} += sky·(1 + N·û)/2 + ground·(1 − N·û)/2, the back side
  // (Gouraud, LM_BOTH_SIDES) with −N: the weights swapped. lm_hemi[k]: m[0].xyz û in view
  // coordinates (per render), m[1].rgb sky·i, m[2].rgb ground·i (lightmodel.shaders.LAYOUT)
  for (int k = 0; k < LM_N_HEMI; ++k)
  {
    mat4 lm_h = lm_hemi[k];
    float lm_u = dot(N, lm_h[0].xyz);
    float lm_ws = (1.0 + lm_u) * 0.5;
    float lm_wg = (1.0 - lm_u) * 0.5;
    ${A} += lm_h[1].rgb * lm_ws + lm_h[2].rgb * lm_wg;
#ifdef LM_BOTH_SIDES
    Ab += lm_h[1].rgb * lm_wg + lm_h[2].rgb * lm_ws;
#endif
  }
#endif

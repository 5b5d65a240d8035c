    // directional: m[0].xyz the unit vector towards the light, m[1] Ld·i, m[2] Ls·i (LAYOUT)
    mat4 lm_m = lm_dir[k];
    L = lm_m[0].xyz;
#if defined(LM_SH_DIR) && defined(LM_SHADOWS)
    float lm_f = lm_dir_sh[k];
#define LM_F(x) (x * lm_f)
#else
#define LM_F(x) x
#endif

    // point, constant attenuation (folded into m[1] Ld·i and m[2] Ls·i): m[0].xyz the position
    mat4 lm_m = lm_pt[k];
    L = lm_normalize(lm_m[0].xyz - P);
#if defined(LM_SH_PT) && defined(LM_SHADOWS)
    float lm_f = lm_pt_sh[k];
#define LM_F(x) (x * lm_f)
#else
#define LM_F(x) x
#endif

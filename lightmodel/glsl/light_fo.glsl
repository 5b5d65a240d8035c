    // point or spot with fall-off f = att·spot: two mat4 per light (LAYOUT)
    mat4 lm_m = lm_fo[2 * k];
    vec3 lm_toL = lm_m[0].xyz - P;
    L = lm_normalize(lm_toL);
    float lm_f = lm_attenuation(lm_toL, L, lm_m[3].xyz) * lm_spot(L, lm_fo[2 * k + 1][0].xyz, vec2(lm_m[0].w, lm_m[1].w));
#if defined(LM_SH_FO) && defined(LM_SHADOWS)
    lm_f *= lm_fo_sh[k];
#endif
#define LM_F(x) (x * lm_f)

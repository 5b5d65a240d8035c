#ifdef LM_LOOP
  // ${n} ${kind} light(s), one fixed-count loop over lm_${group}
  for (int k = 0; k < ${n}; ++k)
  {
#else
  // light ${k} of lm_${group}: ${kind}
  {
    const int k = ${k};
#endif
#include <light_${group}>
    NdotL = dot(N, L);
    if (NdotL > 0.0)
    {
#ifdef LM_DIFFUSE
      ${D} += LM_F(NdotL) * lm_m[1].rgb;
#endif
#if defined(LM_SPECULAR) && defined(LM_SHARED_COLOUR)
      ${S} += LM_F(lm_specular(V, 2.0 * NdotL * N - L, lm_ns, lm_zero_pow)) * lm_m[1].rgb;
#elif defined(LM_SPECULAR)
      ${S} += LM_F(lm_specular(V, 2.0 * NdotL * N - L, lm_ns, lm_zero_pow)) * lm_m[2].rgb;
#endif
    }
#ifdef LM_BOTH_SIDES
    else if (NdotL < 0.0)
    {
#ifdef LM_DIFFUSE
      Db -= LM_F(NdotL) * lm_m[1].rgb;
#endif
#if defined(LM_SPECULAR) && defined(LM_SHARED_COLOUR)
      Sb += LM_F(lm_specular(V, 2.0 * NdotL * N - L, lm_ns, lm_zero_pow)) * lm_m[1].rgb;
#elif defined(LM_SPECULAR)
      Sb += LM_F(lm_specular(V, 2.0 * NdotL * N - L, lm_ns, lm_zero_pow)) * lm_m[2].rgb;
#endif
    }
#endif
#undef LM_F
  }

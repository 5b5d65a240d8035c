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
#ifdef LM_BOTH_SIDES
    // N.L > 0 lights the front (N), N.L < 0 the back (-N): the same |N.L| and the same
    // R = 2(N.L)N - L, so each light is evaluated once and added to the side it lights. No
    // branch: on a SIMD rasteriser a branch costs a select per sum and channel where it joins,
    // and these are two scalar ones. |N.L| is taken as 0 where N.L is 0 or NaN (which adds
    // nothing), and the specular factor only where that is not 0.
    {
      bool lm_front = NdotL > 0.0;
      float lm_a = (lm_front || NdotL < 0.0) ? abs(NdotL) : 0.0;
#ifdef LM_DIFFUSE
      vec3 lm_d = LM_F(lm_a) * lm_m[1].rgb;
      ${D} += lm_front ? lm_d : vec3(0.0);
      Db += lm_front ? vec3(0.0) : lm_d;
#endif
#ifdef LM_SPECULAR
      float lm_sp = (lm_a > 0.0) ? lm_lobe(N, L, V, NdotL, lm_ns, lm_zero_pow) : 0.0;
#endif
#if defined(LM_SPECULAR) && defined(LM_SHARED_COLOUR)
      vec3 lm_s = LM_F(lm_sp) * lm_m[1].rgb;
#elif defined(LM_SPECULAR)
      vec3 lm_s = LM_F(lm_sp) * lm_m[2].rgb;
#endif
#ifdef LM_SPECULAR
      ${S} += lm_front ? lm_s : vec3(0.0);
      Sb += lm_front ? vec3(0.0) : lm_s;
#endif
    }
#else
    if (NdotL > 0.0)
    {
#ifdef LM_DIFFUSE
      ${D} += LM_F(NdotL) * lm_m[1].rgb;
#endif
#if defined(LM_SPECULAR) && defined(LM_SHARED_COLOUR)
      ${S} += LM_F(lm_lobe(N, L, V, NdotL, lm_ns, lm_zero_pow)) * lm_m[1].rgb;
#elif defined(LM_SPECULAR)
      ${S} += LM_F(lm_lobe(N, L, V, NdotL, lm_ns, lm_zero_pow)) * lm_m[2].rgb;
#endif
    }
#endif
#undef LM_F
  }

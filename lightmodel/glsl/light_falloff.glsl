  // light ${i}: ${kind}
  {
    vec3 lm_toL = ${vec} - P;
    L = lm_normalize(lm_toL);
    NdotL = dot(N, L);
    float lm_f = ${f};
    if (NdotL ${cmp} 0.0)
    {
  ${body}
    }
  }

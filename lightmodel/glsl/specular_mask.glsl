#ifdef LM_SPECULAR
  // V = 0 (eye at the point): no specular for ns > 0; ns = 0 keeps 0^0 = 1
  float lm_Vmask = (dot(V, V) > 0.0 || lm_ns == 0.0) ? 1.0 : 0.0;
#ifdef LM_SHADING_GOURAUD
  Sf *= lm_Vmask;
#ifndef LM_ONE_SIDE
  Sb *= lm_Vmask;
#endif
#else
  S *= lm_Vmask;
#endif
#endif

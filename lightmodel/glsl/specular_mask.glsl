// V = 0 (eye at the point): no specular for ns > 0; ns = 0 keeps 0^0 = 1. The dot form of
// Phong's lobe needs no mask: V = 0 gives V.R = 0, hence lm_zero_pow, which is the same.
#if defined(LM_SPECULAR) && (!defined(LM_SPECULAR_DOT) || defined(LM_BLINN))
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

#ifdef LM_SPECULAR
#ifdef LM_VTK_MATERIAL
  float lm_ns = specularPower;  // VTK's, per fragment (the backface property's on back faces)
#endif
  float lm_zero_pow = (lm_ns == 0.0) ? 1.0 : 0.0;  // the factor where V.R <= 0: 0^0 = 1
#endif

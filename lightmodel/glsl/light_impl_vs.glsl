#ifdef LM_VS_NORMALS
  // lightmodel: normals through lm.normal_matrix of the model-view matrix
  mat3 lm_NormalMatrix = mat3(lm_nm0, lm_nm1, lm_nm2);
#if defined(LM_SHADING_GOURAUD) && (defined(LM_LIT) || defined(LM_HEMI))
#include <gouraud_vs>
#else
  normalVCVSOutput = lm_NormalMatrix * normalMC;
#endif
#endif
//VTK::Light::Impl

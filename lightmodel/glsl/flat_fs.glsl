#ifdef LM_VERTEX_VC
  // flat: VTK's scaled derivatives (as its own face normal): no underflow at tiny scene scales
  float lm_dscale = 1.0 / max(length(fwidth(vertexVC.xyz)), 1e-30);
  vec3 lm_dPdx = dFdx(vertexVC.xyz) * lm_dscale;
  vec3 lm_dPdy = dFdy(vertexVC.xyz) * lm_dscale;
#endif
//VTK::UniformFlow::Impl

//LM::Light::Impl
  {
  // lightmodel: Gouraud: the per-vertex light sums of the vertex stage, interpolated, picked
  // per side and combined with the colour per fragment, clamped per fragment
#ifdef LM_DIFFUSE
  vec3 D = gl_FrontFacing ? lm_DfVSOutput : lm_DbVSOutput;
#else
  vec3 D = vec3(0.0);
#endif
#ifdef LM_SPECULAR
  vec3 S = gl_FrontFacing ? lm_SfVSOutput : lm_SbVSOutput;
#else
  vec3 S = vec3(0.0);
#endif
${scalar_colour}
#include <combine>
  gl_FragData[0] = vec4(clamp(lm_rgb, 0.0, 1.0), opacity);
  }

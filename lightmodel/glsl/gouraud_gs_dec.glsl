//VTK::Light::Dec
// lightmodel: Gouraud's per-vertex sums, passed through VTK's geometry shader
${defines}
#ifdef LM_DIFFUSE
in vec3 lm_DfVSOutput[];
out vec3 lm_DfGSOutput;
#ifndef LM_ONE_SIDE
in vec3 lm_DbVSOutput[];
out vec3 lm_DbGSOutput;
#endif
#endif
#ifdef LM_SPECULAR
in vec3 lm_SfVSOutput[];
out vec3 lm_SfGSOutput;
#ifndef LM_ONE_SIDE
in vec3 lm_SbVSOutput[];
out vec3 lm_SbGSOutput;
#endif
#endif
#ifdef LM_HEMI
in vec3 lm_AfVSOutput[];
out vec3 lm_AfGSOutput;
#ifndef LM_ONE_SIDE
in vec3 lm_AbVSOutput[];
out vec3 lm_AbGSOutput;
#endif
#endif
in vec3 lm_IfVSOutput[];
out vec3 lm_IfGSOutput;
#ifndef LM_ONE_SIDE
in vec3 lm_IbVSOutput[];
out vec3 lm_IbGSOutput;
#endif

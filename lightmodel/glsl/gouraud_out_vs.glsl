// Gouraud's per-vertex light sums, front and back, handed to the fragment stage
#ifdef LM_DIFFUSE
out vec3 lm_DfVSOutput;
out vec3 lm_DbVSOutput;
#endif
#ifdef LM_SPECULAR
out vec3 lm_SfVSOutput;
out vec3 lm_SbVSOutput;
#endif
#ifdef LM_HEMI
out vec3 lm_AfVSOutput;
out vec3 lm_AbVSOutput;
#endif

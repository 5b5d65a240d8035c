// Gouraud's per-vertex light sums, front and back (LM_ONE_SIDE: the side drawn), handed to
// the fragment stage
#ifdef LM_DIFFUSE
out vec3 lm_DfVSOutput;
#ifndef LM_ONE_SIDE
out vec3 lm_DbVSOutput;
#endif
#endif
#ifdef LM_SPECULAR
out vec3 lm_SfVSOutput;
#ifndef LM_ONE_SIDE
out vec3 lm_SbVSOutput;
#endif
#endif
#ifdef LM_HEMI
out vec3 lm_AfVSOutput;
#ifndef LM_ONE_SIDE
out vec3 lm_AbVSOutput;
#endif
#endif

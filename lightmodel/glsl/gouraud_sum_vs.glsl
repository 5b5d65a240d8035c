  // the intensity per side with c = 1 (lm_summed). The ladder is linear in the sums, so it
  // interpolates as they do: where VTK's colour is the property's alone (c = 1 on every
  // fragment) the fragment stage reads these two (three floats per side) instead of the sums
  // (six), which is most of Gouraud's cost on meshes denser than the pixels.
#ifdef LM_HEMI
#define LM_AF Af
#define LM_AB Ab
#else
#define LM_AF vec3(0.0)
#define LM_AB vec3(0.0)
#endif
  lm_IfVSOutput = lm_summed(Df, Sf, LM_AF);
#ifndef LM_ONE_SIDE
  lm_IbVSOutput = lm_summed(Db, Sb, LM_AB);
#endif

#ifdef LM_DIFFUSE
  lm_DfVSOutput = Df;
#ifndef LM_ONE_SIDE
  lm_DbVSOutput = Db;
#endif
#endif
#ifdef LM_SPECULAR
  lm_SfVSOutput = Sf;
#ifndef LM_ONE_SIDE
  lm_SbVSOutput = Sb;
#endif
#endif
#ifdef LM_HEMI
  lm_AfVSOutput = Af;
#ifndef LM_ONE_SIDE
  lm_AbVSOutput = Ab;
#endif
#endif

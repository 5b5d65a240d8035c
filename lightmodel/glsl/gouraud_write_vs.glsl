#ifdef LM_DIFFUSE
  lm_DfVSOutput = Df;
  lm_DbVSOutput = Db;
#endif
#ifdef LM_SPECULAR
  lm_SfVSOutput = Sf;
  lm_SbVSOutput = Sb;
#endif
#ifdef LM_HEMI
  lm_AfVSOutput = Af;
  lm_AbVSOutput = Ab;
#endif

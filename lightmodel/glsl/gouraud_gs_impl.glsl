//VTK::Light::Impl
#ifdef LM_DIFFUSE
    lm_DfGSOutput = lm_DfVSOutput[i];
    lm_DbGSOutput = lm_DbVSOutput[i];
#endif
#ifdef LM_SPECULAR
    lm_SfGSOutput = lm_SfVSOutput[i];
    lm_SbGSOutput = lm_SbVSOutput[i];
#endif
#ifdef LM_HEMI
    lm_AfGSOutput = lm_AfVSOutput[i];
    lm_AbGSOutput = lm_AbVSOutput[i];
#endif

//VTK::Light::Impl
#ifdef LM_DIFFUSE
    lm_DfGSOutput = lm_DfVSOutput[i];
#ifndef LM_ONE_SIDE
    lm_DbGSOutput = lm_DbVSOutput[i];
#endif
#endif
#ifdef LM_SPECULAR
    lm_SfGSOutput = lm_SfVSOutput[i];
#ifndef LM_ONE_SIDE
    lm_SbGSOutput = lm_SbVSOutput[i];
#endif
#endif
#ifdef LM_HEMI
    lm_AfGSOutput = lm_AfVSOutput[i];
#ifndef LM_ONE_SIDE
    lm_AbGSOutput = lm_AbVSOutput[i];
#endif
#endif
    lm_IfGSOutput = lm_IfVSOutput[i];
#ifndef LM_ONE_SIDE
    lm_IbGSOutput = lm_IbVSOutput[i];
#endif

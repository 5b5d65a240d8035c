//VTK::Light::Dec
// lightmodel
${defines}
#include <common>
#ifndef LM_SHADING_GOURAUD
#ifdef LM_SPECULAR
#include <specular>
#endif
#if LM_N_FO > 0
#include <falloff>
#endif
#endif
#ifdef LM_LINEAR
#include <color_space>
#endif
#if defined(LM_SHADING_GOURAUD) && defined(LM_DIFFUSE)
// Gouraud's per-vertex sums, through VTK's geometry shader where it has one (LM_GS)
#ifdef LM_GS
in vec3 lm_DfGSOutput;
#define lm_Df lm_DfGSOutput
#ifndef LM_ONE_SIDE
in vec3 lm_DbGSOutput;
#define lm_Db lm_DbGSOutput
#endif
#else
in vec3 lm_DfVSOutput;
#define lm_Df lm_DfVSOutput
#ifndef LM_ONE_SIDE
in vec3 lm_DbVSOutput;
#define lm_Db lm_DbVSOutput
#endif
#endif
#endif
#if defined(LM_SHADING_GOURAUD) && defined(LM_SPECULAR)
#ifdef LM_GS
in vec3 lm_SfGSOutput;
#define lm_Sf lm_SfGSOutput
#ifndef LM_ONE_SIDE
in vec3 lm_SbGSOutput;
#define lm_Sb lm_SbGSOutput
#endif
#else
in vec3 lm_SfVSOutput;
#define lm_Sf lm_SfVSOutput
#ifndef LM_ONE_SIDE
in vec3 lm_SbVSOutput;
#define lm_Sb lm_SbVSOutput
#endif
#endif
#endif
#if defined(LM_SHADING_GOURAUD) && defined(LM_HEMI)
#ifdef LM_GS
in vec3 lm_AfGSOutput;
#define lm_Af lm_AfGSOutput
#ifndef LM_ONE_SIDE
in vec3 lm_AbGSOutput;
#define lm_Ab lm_AbGSOutput
#endif
#else
in vec3 lm_AfVSOutput;
#define lm_Af lm_AfVSOutput
#ifndef LM_ONE_SIDE
in vec3 lm_AbVSOutput;
#define lm_Ab lm_AbVSOutput
#endif
#endif
#endif
#if defined(LM_SHADING_GOURAUD) && (defined(LM_LIT) || defined(LM_HEMI))
// and its intensity per side with c = 1 (read where VTK's colour is the property's alone)
#ifdef LM_GS
in vec3 lm_IfGSOutput;
#define lm_If lm_IfGSOutput
#ifndef LM_ONE_SIDE
in vec3 lm_IbGSOutput;
#define lm_Ib lm_IbGSOutput
#endif
#else
in vec3 lm_IfVSOutput;
#define lm_If lm_IfVSOutput
#ifndef LM_ONE_SIDE
in vec3 lm_IbVSOutput;
#define lm_Ib lm_IbVSOutput
#endif
#endif
#endif

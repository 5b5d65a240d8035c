//VTK::Light::Dec
// lightmodel
${defines}
#include <common>
#ifdef LM_SHADING_GOURAUD
#ifndef LM_ONE_SIDE
#define LM_BOTH_SIDES 1  // per vertex: N.L > 0 lights the front, N.L < 0 the back
#endif
#ifdef LM_SPECULAR
#include <specular>
#endif
#if LM_N_FO > 0
#include <falloff>
#endif
#include <gouraud_out_vs>
#include <gouraud_sum_out_vs>
#endif

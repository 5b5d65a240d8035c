//VTK::Light::Dec
#if __VERSION__ >= 300
// lightmodel for vtk.js (WebGL2): Gouraud's vertex stage, the variant's values as constants
${defines}
${constants}
#define LM_BOTH_SIDES 1  // per vertex: N.L > 0 lights the front, N.L < 0 the back
#include <common>
#ifdef LM_SPECULAR
#include <specular>
#endif
#if LM_N_FO > 0
#include <falloff>
#endif
#include <gouraud_out_vs>
#endif

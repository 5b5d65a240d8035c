//VTK::PositionVC::Dec
#if __VERSION__ >= 300
// lightmodel for vtk.js (WebGL2): the variant, its values as constants
${defines}
${constants}
#ifdef LM_SHADING_GOURAUD
// Gouraud's per-vertex light sums, from the vertex stage (vtkjs_gouraud_vs)
#ifdef LM_DIFFUSE
in vec3 lm_DfVSOutput;
in vec3 lm_DbVSOutput;
#endif
#ifdef LM_SPECULAR
in vec3 lm_SfVSOutput;
in vec3 lm_SbVSOutput;
#endif
#else
// vtk.js sets it for its vertex shader; the same program's fragment stage reads it too
uniform mat4 MCVCMatrix;
#include <common>
#ifdef LM_SPECULAR
#include <specular>
#endif
#if LM_N_FO > 0
#include <falloff>
#endif
#endif
#endif

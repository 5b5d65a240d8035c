//VTK::PositionVC::Dec
#if __VERSION__ >= 300
// lightmodel for vtk.js (WebGL2): the variant, its values as constants
${defines}
${constants}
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

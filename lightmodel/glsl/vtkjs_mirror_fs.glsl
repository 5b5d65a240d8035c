#if __VERSION__ >= 300
// lightmodel: the actor's matrix mirrors, so what faces the viewer is rasterised as a back
// face; vtk.js's two-sided normal flip and backface colours then ask about the outer side
#define gl_FrontFacing (!gl_FrontFacing)
#endif
//VTK::Normal::Dec

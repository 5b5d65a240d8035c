// lightmodel: an actor whose matrix mirrors (det < 0) reverses the winding of its
// triangles, so what faces the viewer is rasterised as a back face. Every test of
// gl_FrontFacing below (VTK's two-sided normal flip, its backface property, lightmodel's
// Gouraud side) then asks "does the outer side of the surface face the viewer?".
#define gl_FrontFacing (gl_FrontFacing != (lm_mirror != 0))
//VTK::Normal::Dec

// lightmodel: where vtk.js lights (a lit program, in WebGL2) its own lighting code is compiled out
// and lightmodel's takes its place; elsewhere (no light on, lighting off, WebGL1) vtk.js's stays
#if __VERSION__ >= 300 && defined(LM_VERTEX_VC)
//LM::Light::Impl
#else
//VTK::Light::Impl
#endif

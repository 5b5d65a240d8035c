  // the intensity per side with c = 1: the fragment stage's ladder (combine.glsl) on the sums.
  // It is linear in them, so it interpolates as they do: where VTK's colour is the property's
  // alone (c = 1 on every fragment) the fragment stage reads these two (three floats per side)
  // instead of the sums (six), which is most of Gouraud's cost on meshes denser than the pixels.
  {
    const vec3 lm_c = vec3(1.0);
#ifdef LM_DIFFUSE
    vec3 D = Df;
#endif
#ifdef LM_SPECULAR
    vec3 S = Sf;
#endif
#ifdef LM_HEMI
    vec3 A = Af;
#endif
#include <combine>
    lm_IfVSOutput = lm_rgb;
  }
#ifndef LM_ONE_SIDE
  {
    const vec3 lm_c = vec3(1.0);
#ifdef LM_DIFFUSE
    vec3 D = Db;
#endif
#ifdef LM_SPECULAR
    vec3 S = Sb;
#endif
#ifdef LM_HEMI
    vec3 A = Ab;
#endif
#include <combine>
    lm_IbVSOutput = lm_rgb;
  }
#endif

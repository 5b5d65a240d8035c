// Gouraud's intensity per side with c = 1 (gouraud_sum_vs.glsl), handed to the fragment stage
// beside the sums (gouraud_out_vs.glsl). The fragment stage reads either these or the sums
// (gouraud_fs.glsl); the linker drops the set it does not read.
out vec3 lm_IfVSOutput;
#ifndef LM_ONE_SIDE
out vec3 lm_IbVSOutput;
#endif

// lm_summed(D, S, A): the fragment stage's ladder (combine.glsl) on one side's sums, with c = 1
// (a term the variant lacks is not read)
vec3 lm_summed(vec3 D, vec3 S, vec3 A)
{
  const vec3 lm_c = vec3(1.0);
#include <combine>
  return lm_rgb;
}

// Gouraud's intensity per side with c = 1 (gouraud_sum_vs.glsl), handed to the fragment stage
// beside the sums (gouraud_out_vs.glsl). The fragment stage reads either these or the sums
// (gouraud_fs.glsl); the linker drops the set it does not read.
out vec3 lm_IfVSOutput;
#ifndef LM_ONE_SIDE
out vec3 lm_IbVSOutput;
#endif
